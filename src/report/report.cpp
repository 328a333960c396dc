#include "report/report.hpp"

#include <fstream>
#include <iterator>
#include <system_error>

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

ReportSummary write_report(const std::filesystem::path& dir, const ReportOptions& options,
                           ProgressBar* progress) {
  validate(options.animation);
  const Json summary = read_run_summary(dir / "summary.json");
  const Model model = load_run_model(dir, summary);
  const RobotLogReader log(model, read_csv_table(dir / "log.csv"));
  const std::vector<std::string>& columns = log.log().columns;

  const std::vector<FigureSpec> specs = standard_figures(model, columns);
  const int frames = animation_frame_count(log.end_time_s() - log.start_time_s(),
                                           options.animation.fps, options.animation.slowmo);
  // Work in rough seconds of this machine, so the bar moves evenly across the stages.
  const double figure_work = 0.15, frame_work = 0.006, gif_work = 0.3 + 0.003 * frames;
  const double total = figure_work * static_cast<double>(specs.size()) + frame_work * frames +
                       gif_work + 0.1;
  auto advance = [&](double done) {
    if (progress != nullptr) progress->update(done / total);
  };

  ReportSummary made;
  if (progress) progress->set_label("figures  ");
  made.contents.figures = write_figures(dir, specs, log.log(), [&](int done, int) {
    advance(figure_work * done);
  });
  const double after_figures = figure_work * static_cast<double>(specs.size());

  if (progress) progress->set_label("animation");
  AnimationOptions animation = options.animation;
  if (animation.title.empty()) animation.title = summary.value("scenario", std::string());
  const AnimationFiles video = write_animation(model, log, dir, animation, [&](int done, int) {
    advance(after_figures + frame_work * done);
  });
  made.contents.mp4 = video.mp4.filename();
  made.contents.gif = video.gif.filename();
  made.contents.slowmo = animation.slowmo;
  made.frames = video.frames;
  advance(after_figures + frame_work * frames + gif_work);

  if (progress) progress->set_label("snapshots");
  write_snapshots(model, log, dir / "snapshots.png", options.snapshot_poses);
  made.contents.snapshots = "snapshots.png";

  made.html = std::filesystem::absolute(dir / "report.html");
  write_file_atomically(made.html, report_html(summary, made.contents));
  advance(total);
  return made;
}

}  // namespace bipedsim
