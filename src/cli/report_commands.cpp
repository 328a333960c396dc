#include "cli/report_commands.hpp"

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "core/number_pair.hpp"
#include "io/external_tool.hpp"
#include "report/figures.hpp"

namespace bipedsim {
namespace {

// "640x360" -> width, height.
void parse_video_size(const std::string& text, AnimationOptions& options) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    throw InputError(SourceLocation{"--video-size", 0, 0},
                     "'" + text + "': expected WIDTHxHEIGHT in pixels, e.g. 640x360");
  options.width_px = w;
  options.height_px = h;
}

int make_report(const std::filesystem::path& dir, const RunReportOptions& options) {
  ProgressBar bar("report", progress_wanted(options.quiet));
  const ReportSummary made = write_report(dir, options.report, &bar);
  bar.finish();
  fmt::print("report: {} ({} figures, animation {} frames: {}, {}; {})\n", made.html.string(),
             made.contents.figures.size(), made.frames, made.contents.mp4.string(),
             made.contents.gif.string(), made.contents.snapshots.string());
  return 0;
}

}  // namespace

void add_run_report_options(CLI::App& command, RunReportOptions& options, bool with_no_report) {
  if (with_no_report)
    command.add_flag("--no-report", options.no_report,
                     "Write only log.csv, summary.json and model.yaml: no figures, animation or\n"
                     "report.html (and no need for gnuplot or ffmpeg)");
  command.add_flag("--quiet,-q", options.quiet, "No progress bar");
  command.add_option("--slowmo", options.report.animation.slowmo,
                     "Slow motion: video seconds per simulated second (default 1, real time)")
      ->type_name("K")
      ->check(CLI::PositiveNumber);
  command.add_option("--fps", options.report.animation.fps, "Animation frame rate (default 30)")
      ->type_name("N")
      ->check(CLI::PositiveNumber);
  command
      .add_option_function<std::string>(
          "--video-size",
          [&options](const std::string& text) { parse_video_size(text, options.report.animation); },
          "Animation frame size, even numbers (default 640x360)")
      ->type_name("WxH");
}

int report_after_run(const std::filesystem::path& model_file, const std::filesystem::path& out,
                     const RunReportOptions& options) {
  save_model_copy(model_file, out);
  if (options.no_report) return 0;
  try {
    return make_report(out, options);
  } catch (const MissingToolError& e) {
    std::fflush(stdout);
    fmt::print(stderr, "error: {}\n", no_report_message(e, out));
    return kExitMissingTool;
  }
}

void register_report_commands(CLI::App& app,
                              std::function<void(std::function<int()>)> set_action) {
  struct ReportArgs {
    std::string dir;
    RunReportOptions options;
  };
  auto report_args = std::make_shared<ReportArgs>();
  auto* report = app.add_subcommand(
      "report", "Remake DIR's figures, animation, snapshots and report.html from DIR/log.csv,\n"
                "DIR/summary.json and DIR/model.yaml, without simulating again");
  report->add_option("dir", report_args->dir, "A folder written by 'bipedsim run'")
      ->required()
      ->type_name("DIR");
  add_run_report_options(*report, report_args->options, false);
  report->footer("Writes DIR/figures/*.{png,svg,gp}, DIR/animation.mp4, DIR/animation.gif,\n"
                 "DIR/snapshots.png and DIR/report.html (docs/report.md).");
  report->callback([report_args, set_action] {
    set_action([report_args] { return make_report(report_args->dir, report_args->options); });
  });

  struct PlotArgs {
    std::string log;
    std::vector<std::string> columns;
    std::string output = "plot.png";
    std::string x = "time_s";
    std::optional<double> from, to;
    std::string ylim;
  };
  auto plot_args = std::make_shared<PlotArgs>();
  auto* plot = app.add_subcommand("plot", "Plot columns of a log (CSV) with gnuplot");
  plot->add_option("log", plot_args->log, "The log, e.g. results/paper_stand/log.csv")
      ->required()
      ->type_name("LOG");
  plot->add_option("columns", plot_args->columns, "Columns to plot, in one panel")
      ->required()
      ->type_name("COLUMN");
  plot->add_option("-o,--output", plot_args->output,
                   "Output file, .png or .svg (default plot.png); the gnuplot script goes beside "
                   "it as <stem>.gp")
      ->type_name("FILE");
  plot->add_option("--x", plot_args->x, "Column for the x axis (default time_s)")
      ->type_name("COLUMN");
  plot->add_option("--from", plot_args->from,
                   "Draw the rows from this x on (s for time), at full resolution")
      ->type_name("X");
  plot->add_option("--to", plot_args->to, "... up to this x")->type_name("X");
  plot->add_option("--ylim", plot_args->ylim, "The y axis from LOW to HIGH, e.g. -50,100")
      ->type_name("LOW,HIGH");
  plot->callback([plot_args, set_action] {
    set_action([plot_args] {
      PlotRange range{plot_args->from, plot_args->to, std::nullopt};
      if (!plot_args->ylim.empty())
        range.y_limits = parse_number_pair(plot_args->ylim, "--ylim", "-50,100");
      plot_log_columns(plot_args->log, plot_args->columns, plot_args->output, plot_args->x, range);
      fmt::print("{}\n", plot_args->output);
      return 0;
    });
  });
}

}  // namespace bipedsim
