#include "report/report.hpp"

#include <atomic>
#include <exception>
#include <fstream>
#include <iterator>
#include <mutex>
#include <system_error>
#include <thread>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "io/csv.hpp"
#include "report/figures.hpp"

namespace bipedsim {

void save_model_copy(const std::filesystem::path& model_file, const std::filesystem::path& dir) {
  std::ifstream in(model_file, std::ios::binary);
  if (!in) throw InputError(SourceLocation{model_file.string(), 0, 0}, "cannot read the model file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / kRunModelFile, text);
}

namespace {

// The model of a run: its copy in the folder, else the file summary.json names (as it was
// written, then relative to the folder).
Model load_run_model(const std::filesystem::path& dir, const Json& summary) {
  if (std::filesystem::exists(dir / kRunModelFile)) return load_model((dir / kRunModelFile).string());
  const std::string named = summary.value("model_file", std::string());
  for (const std::filesystem::path& candidate : {std::filesystem::path(named), dir / named})
    if (!named.empty() && std::filesystem::exists(candidate)) return load_model(candidate.string());
  throw InputError(SourceLocation{(dir / kRunModelFile).string(), 0, 0},
                   fmt::format("no model to draw the robot with: {} is missing and summary.json's "
                               "model_file '{}' was not found",
                               kRunModelFile, named));
}

}  // namespace

std::string no_report_message(const MissingToolError& e, const std::filesystem::path& dir) {
  return fmt::format("no report: {}\n(log.csv and summary.json are written in {})", e.what(),
                     dir.string());
}

ReportSummary write_report(const std::filesystem::path& dir, const ReportOptions& options,
                           ProgressBar* progress) {
  validate(options.animation);
  const Json summary = read_run_summary(dir / "summary.json");
  const Model model = load_run_model(dir, summary);
  const RobotLogReader log(model, read_csv_table(dir / "log.csv"));
  // Both programs are looked for before either starts, gnuplot first as it always was.
  find_gnuplot();
  find_ffmpeg();

  const std::vector<FigureSpec> specs = standard_figures(model, log.log().columns);
  const int frames = animation_frame_count(log.end_time_s() - log.start_time_s(),
                                           options.animation.fps, options.animation.slowmo);
  // Work in rough CPU seconds of a 2-core machine, so the bar moves evenly while figures and
  // frames are drawn side by side; the GIF's palette is used after the last frame.
  const double figure_work = 0.07, frame_work = 0.006, gif_work = 0.1 + 0.002 * frames;
  const double total = figure_work * static_cast<double>(specs.size()) + frame_work * frames +
                       gif_work + 0.1;
  std::atomic<int> figures_done{0}, frames_done{0};
  std::atomic<bool> gif_done{false};
  std::mutex advancing;  // the two threads' updates in order: the bar never steps back
  auto advance = [&] {
    if (progress == nullptr) return;
    const std::lock_guard lock(advancing);
    progress->update((figure_work * figures_done + frame_work * frames_done +
                      (gif_done ? gif_work : 0.0)) / total);
  };

  ReportSummary made;
  if (progress) progress->set_label("drawing  ");
  // The figures' gnuplot processes run while this thread draws the frames and ffmpeg encodes
  // them; the figures' error comes first, as when they were drawn first.
  std::exception_ptr figures_error, animation_error;
  std::jthread figures([&] {
    try {
      made.contents.figures = write_figures(dir, specs, log.log(), [&](int done, int) {
        figures_done = done;
        advance();
      });
    } catch (...) {
      figures_error = std::current_exception();
    }
  });

  AnimationOptions animation = options.animation;
  if (animation.title.empty()) animation.title = summary.value("scenario", std::string());
  try {
    const AnimationFiles video = write_animation(model, log, dir, animation, [&](int done, int) {
      frames_done = done;
      advance();
    });
    made.contents.mp4 = video.mp4.filename();
    made.contents.gif = video.gif.filename();
    made.contents.slowmo = animation.slowmo;
    made.frames = video.frames;
    gif_done = true;
    advance();

    if (progress) progress->set_label("snapshots");
    write_snapshots(model, log, dir / "snapshots.png", options.snapshot_poses);
    made.contents.snapshots = "snapshots.png";
  } catch (...) {
    animation_error = std::current_exception();
  }
  figures.join();
  if (figures_error) std::rethrow_exception(figures_error);
  if (animation_error) std::rethrow_exception(animation_error);

  made.html = std::filesystem::absolute(dir / "report.html");
  write_file_atomically(made.html, report_html(summary, made.contents));
  if (progress) progress->update(1.0);
  return made;
}

}  // namespace bipedsim
