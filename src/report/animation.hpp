#pragma once
// The walk as moving and still pictures, drawn from the log with Cairo:
//   animation.mp4   H.264, frames drawn with draw_scene and piped raw to ffmpeg (Debian ffmpeg)
//   animation.gif   the same, at a lower frame rate and size, made by the same ffmpeg from the
//                   same frames
//   snapshots.png   the run as a row of poses at even times, labelled A, B, C ... (the paper's
//                   figure 5)
// Real time by default: a video second is a simulated second; slowmo K makes it K seconds.
#include <filesystem>
#include <functional>
#include <string>

#include "model/model.hpp"
#include "report/robot_drawing.hpp"

namespace bipedsim {

struct AnimationOptions {
  int width_px = 640;    ///< even (H.264 with yuv420p needs even sizes)
  int height_px = 360;   ///< even
  double fps = 30.0;
  double slowmo = 1.0;   ///< video seconds per simulated second, >= 1 for slow motion
  int gif_width_px = 480;  ///< at most the video's width
  double gif_fps = 15.0;
  std::string title;     ///< written at the top right of every frame (e.g. the scenario)
};

/// Frames for a span of simulated time: one at the start, then one every 1/(fps·slowmo)
/// simulated seconds up to the end — round(duration·slowmo·fps) + 1.
int animation_frame_count(double duration_s, double fps, double slowmo);

/// Throws InputError when sizes are not even and positive, fps or slowmo not > 0.
void validate(const AnimationOptions& options);

/// Where the camera centres at time t: fixed on the run's middle when the centre of mass moves
/// little, else following it (averaged over a second, so steps do not shake the picture).
class CameraPath {
 public:
  CameraPath(const Model& model, const RobotLogReader& log, double view_width_m);
  double center_x_m(double t_s) const;

 private:
  std::vector<double> time_s_, com_x_m_;
  bool follow_ = false;
  double fixed_x_m_ = 0.0;
};

struct AnimationFiles {
  std::filesystem::path mp4, gif;
  int frames = 0;
  double video_duration_s = 0.0;
};

/// ffmpeg's path on PATH; throws MissingToolError naming its Debian package when it is not.
std::filesystem::path find_ffmpeg();

/// Writes DIR/animation.mp4 and DIR/animation.gif (one ffmpeg process, through .partial names
/// renamed when both are whole). `on_frame(done, total)` after each frame.
/// Throws MissingToolError without ffmpeg, std::runtime_error quoting ffmpeg when it fails.
AnimationFiles write_animation(const Model& model, const RobotLogReader& log,
                               const std::filesystem::path& run_dir,
                               const AnimationOptions& options,
                               const std::function<void(int, int)>& on_frame = {});

/// Writes `png`: `poses` panels side by side, each centred on the robot at its time.
void write_snapshots(const Model& model, const RobotLogReader& log,
                     const std::filesystem::path& png, int poses = 8, int panel_width_px = 220,
                     int height_px = 360);

}  // namespace bipedsim
