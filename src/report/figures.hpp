#pragma once
// Figures: plots of a run's log drawn by gnuplot (Debian gnuplot-nox), as PNG and SVG.
//
// The standard figures of a run (DIR/figures/<name>.{png,svg}, each with the gnuplot script
// <name>.gp that drew it and the data it read, <name>.csv; `cd DIR && gnuplot figures/<name>.gp`
// redraws it):
//   joint_<joint>   per servo: desired angle, servo torque, measured angle over time (the
//                   paper's figures 6 and 7)
//   contact_<foot>  per foot: the normal force at each of its contact points and the friction
//                   force (the paper's appendix)
//   com_cop         centre of mass (x and z) and centre of pressure (x)
//   tracking_error  desired - measured angle of every servo joint
// Every series is a log column (or the difference of two), so the pictures change when the log
// does and nothing is computed twice. <name>.csv holds the log columns the figure uses at the
// rows its 1000 px can show: per pixel column the first, last, lowest and highest sample of each
// series (report/figure_data.hpp), so every peak is drawn; a non-monotone x keeps every row.
// The figures are drawn by as many gnuplot processes as there are cores.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/csv.hpp"
#include "model/model.hpp"

namespace bipedsim {

/// One curve: a log column over the figure's x column, minus another column when `minus_column` is given.
struct PlotSeries {
  std::string title;
  std::string column;
  std::string minus_column;
};

/// One panel of a figure: its y-axis label (with the unit) and its curves.
struct PlotPanel {
  std::string y_label;
  std::vector<PlotSeries> series;
};

/// A figure: a file name stem, a title, panels stacked top to bottom sharing one x axis (time
/// unless told otherwise).
struct FigureSpec {
  std::string name;
  std::string title;
  std::vector<PlotPanel> panels;
  std::string x_column = "time_s";
  std::string x_label = "time (s)";
  /// The axes' ranges [low, high] (gnuplot's autoscale where not given).
  std::optional<std::pair<double, double>> x_range = std::nullopt, y_range = std::nullopt;
};

/// The standard figures (above) for a model and the columns its log has; a figure whose
/// columns are missing from the log is left out.
std::vector<FigureSpec> standard_figures(const Model& model,
                                         const std::vector<std::string>& log_columns);

/// The unit a log column's name ends in ("N·m" for _Nm, "rad", "m", "N", "J", "s", "0/1" for
/// contact and signal flags, "1/s" for rates), "" when the name does not say.
std::string column_unit(const std::string& column);

/// A gnuplot script that draws `figure` from the CSV `log_file` (as gnuplot opens it, relative
/// to its working folder) into `<output_stem>.png` and `<output_stem>.svg` (or only the
/// formats listed in `formats`: "png", "svg"). Throws InputError naming a missing column.
std::string figure_script(const FigureSpec& figure, const std::vector<std::string>& log_columns,
                          const std::string& log_file, const std::string& output_stem,
                          const std::vector<std::string>& formats = {"png", "svg"});

/// Width of every figure, pixels; its data keeps what this many pixel columns can show.
inline constexpr int kFigureWidth_px = 1000;

/// The files of one drawn figure, relative to the run folder.
struct FigureFiles {
  std::string name, title;
  std::filesystem::path script, png, svg, data;
};

/// gnuplot's path on PATH; throws MissingToolError naming its Debian package when it is not.
std::filesystem::path find_gnuplot();

/// Writes DIR/figures/<name>.csv (figure_data of `log`) and <name>.gp for every figure and runs
/// gnuplot on them in DIR, in std::thread::hardware_concurrency() processes (at least one) side
/// by side, the figures dealt so that they end about together. `on_figure(done, total)` is
/// called as each process ends, one call at a time, from the thread waiting on it. Throws
/// MissingToolError without gnuplot, std::runtime_error quoting gnuplot when it fails.
std::vector<FigureFiles> write_figures(const std::filesystem::path& run_dir,
                                       const std::vector<FigureSpec>& figures, const CsvTable& log,
                                       const std::function<void(int, int)>& on_figure = {});

/// What `bipedsim plot` draws of a log: rows whose x lies in [from, to] (each end optional), the
/// y axis over `y_limits` (autoscaled when not given).
struct PlotRange {
  std::optional<double> from, to;
  std::optional<std::pair<double, double>> y_limits;
};

/// `bipedsim plot`: the named columns of a CSV log over `x_column`, in one panel, into `output`
/// (.png or .svg, by its extension); the script goes beside it as <stem>.gp, the data it reads
/// (figure_data of the log's rows within the range, so a zoom keeps every sample) as <stem>.csv.
/// Throws InputError for an unknown column or extension, when <stem>.csv is the log itself, for
/// a range that is empty (from >= to, low >= high, non-finite ends) or holds no row.
void plot_log_columns(const std::filesystem::path& log, const std::vector<std::string>& columns,
                      const std::filesystem::path& output, const std::string& x_column = "time_s",
                      const PlotRange& range = {});

}  // namespace bipedsim
