#pragma once
// The report of a run folder: from DIR/log.csv, DIR/summary.json and the model (DIR/model.yaml)
// it draws DIR/figures/, DIR/animation.mp4 and .gif, DIR/snapshots.png and DIR/report.html
// (docs/report.md). `bipedsim run` makes it after simulating; `bipedsim report DIR` remakes it
// from the folder alone, without simulating again.
#include <filesystem>
#include <string>

#include "io/external_tool.hpp"
#include "report/animation.hpp"
#include "report/html_report.hpp"
#include "report/progress.hpp"

namespace bipedsim {

struct ReportOptions {
  AnimationOptions animation;
  int snapshot_poses = 8;
};

/// What write_report made, paths relative to the run folder.
struct ReportSummary {
  ReportContents contents;
  std::filesystem::path html;  ///< absolute
  int frames = 0;
};

/// The name of the model copy in a run folder.
inline constexpr const char* kRunModelFile = "model.yaml";

/// Copies the model file into DIR/model.yaml, so the folder holds everything a report needs.
/// Throws InputError when it cannot be read or written.
void save_model_copy(const std::filesystem::path& model_file, const std::filesystem::path& dir);

/// Makes the whole report in DIR (above). `progress` (may be null) is advanced stage by stage.
/// Throws InputError for a missing or malformed log, summary or model; MissingToolError when
/// gnuplot or ffmpeg is not installed.
ReportSummary write_report(const std::filesystem::path& dir, const ReportOptions& options,
                           ProgressBar* progress = nullptr);

/// What a run that wanted its report says when a program was missing (`bipedsim run` after
/// "error: ", Python's MissingToolError): "no report: <e>\n(log.csv and summary.json are
/// written in DIR)".
std::string no_report_message(const MissingToolError& e, const std::filesystem::path& dir);

}  // namespace bipedsim
