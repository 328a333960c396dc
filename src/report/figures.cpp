#include "report/figures.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <exception>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "io/csv.hpp"
#include "io/external_tool.hpp"
#include "io/gnuplot.hpp"
#include "report/figure_data.hpp"

namespace bipedsim {
namespace {

bool has_column(const std::vector<std::string>& columns, const std::string& name) {
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// 1-based gnuplot column number of a log column.
int gnuplot_column(const std::vector<std::string>& columns, const std::string& name,
                   const std::string& figure) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end())
    throw InputError(fmt::format("figure '{}' needs the log column '{}', which the log lacks",
                                 figure, name));
  return static_cast<int>(it - columns.begin()) + 1;
}

constexpr int kPanelHeight_px = 260;

// Figures dealt to at most `processes` groups, the most work first to the least loaded group,
// so that the groups' gnuplot processes end about together. Each group in figure order.
std::vector<std::vector<std::size_t>> balanced_groups(const std::vector<double>& work,
                                                      std::size_t processes) {
  std::vector<std::size_t> order(work.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return work[a] > work[b]; });
  std::vector<std::vector<std::size_t>> groups(std::min(processes, work.size()));
  std::vector<double> load(groups.size(), 0.0);
  for (std::size_t figure : order) {
    const auto least =
        static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    groups[least].push_back(figure);
    load[least] += work[figure];
  }
  for (auto& group : groups) std::sort(group.begin(), group.end());
  return groups;
}

}  // namespace

std::string column_unit(const std::string& column) {
  // Longest suffixes first: "_Nm" before "_m", "_rate" before anything else.
  static const std::vector<std::pair<std::string, std::string>> units = {
      {"_Nm", "N·m"}, {"_rad", "rad"}, {"_N", "N"},       {"_m", "m"},
      {"_J", "J"},    {"_s", "s"},     {"_rate", "1/s"}, {"_contact", "0/1"},
      {"_signal", "0/1"}};
  for (const auto& [suffix, unit] : units)
    if (ends_with(column, suffix)) return unit;
  return "";
}

std::vector<FigureSpec> standard_figures(const Model& model,
                                         const std::vector<std::string>& log_columns) {
  std::vector<FigureSpec> figures;
  const auto& names = model.coordinate_names();
  PlotPanel tracking{"desired - measured angle (rad)", {}};
  for (const std::string& joint : model.actuated_joint_names()) {
    const int coordinate = model.joint_coordinate(joint);
    if (coordinate < 0) continue;
    const std::string measured = names[static_cast<std::size_t>(coordinate)];
    const std::string desired = joint + "_desired_rad", torque = joint + "_torque_Nm";
    if (!has_column(log_columns, desired) || !has_column(log_columns, torque) ||
        !has_column(log_columns, measured))
      continue;  // no servo on this joint: nothing desired to compare with
    figures.push_back(
        {"joint_" + joint,
         joint + ": desired angle, servo torque, measured angle (as the paper's figures 6, 7)",
         {{"desired angle (rad)", {{"desired " + joint, desired, ""}}},
          {"torque (N·m)", {{"torque " + joint, torque, ""}}},
          {"measured angle (rad)",
           {{"measured " + joint, measured, ""}, {"desired " + joint + " (reference)", desired, ""}}}}});
    tracking.series.push_back({"error " + joint, desired, measured});
  }

  const auto& spec = model.spec();
  for (const Body& body : spec.bodies) {
    PlotPanel normal{"normal force (N)", {}};
    for (const Point& point : spec.points)
      if (point.body == body.name && has_column(log_columns, point.name + "_fz_N"))
        normal.series.push_back({"normal " + point.name, point.name + "_fz_N", ""});
    if (normal.series.empty()) continue;
    FigureSpec foot{"contact_" + body.name,
                    body.name + ": ground reaction at each contact point and friction (as the "
                                "paper's appendix)",
                    {normal}};
    if (has_column(log_columns, body.name + "_fx_N"))
      foot.panels.push_back(
          {"friction force (N)", {{"friction " + body.name, body.name + "_fx_N", ""}}});
    figures.push_back(foot);
  }

  FigureSpec balance{"com_cop", "centre of mass and centre of pressure", {}};
  PlotPanel horizontal{"horizontal position x (m)", {}};
  if (has_column(log_columns, "com_x_m")) horizontal.series.push_back({"centre of mass x", "com_x_m", ""});
  if (has_column(log_columns, "cop_x_m"))
    horizontal.series.push_back({"centre of pressure x", "cop_x_m", ""});
  if (!horizontal.series.empty()) balance.panels.push_back(horizontal);
  if (has_column(log_columns, "com_z_m"))
    balance.panels.push_back({"height z (m)", {{"centre of mass z", "com_z_m", ""}}});
  if (!balance.panels.empty()) figures.push_back(balance);

  if (!tracking.series.empty())
    figures.push_back({"tracking_error", "tracking error of every servo joint", {tracking}});
  return figures;
}

std::string figure_script(const FigureSpec& figure, const std::vector<std::string>& log_columns,
                          const std::string& log_file, const std::string& output_stem,
                          const std::vector<std::string>& formats) {
  const int time = gnuplot_column(log_columns, figure.x_column, figure.name);
  const int panels = std::max<int>(1, static_cast<int>(figure.panels.size()));
  // One colour a curve across the whole figure, so panels tell their curves apart at a glance.
  static const char* const palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                        "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  std::size_t curve = 0;
  std::string body;
  body += fmt::format("set multiplot layout {},1 title {}\n", panels, gnuplot_quote(figure.title));
  for (const PlotPanel& panel : figure.panels) {
    body += "set ylabel " + gnuplot_quote(panel.y_label) + "\n";
    std::string plot = "plot ";
    for (std::size_t k = 0; k < panel.series.size(); ++k) {
      const PlotSeries& s = panel.series[k];
      const int y = gnuplot_column(log_columns, s.column, figure.name);
      const std::string using_y =
          s.minus_column.empty()
              ? fmt::format("{}", y)
              : fmt::format("(${}-${})", y, gnuplot_column(log_columns, s.minus_column, figure.name));
      // A reference curve is drawn thin and dashed so the measured one stays in front.
      const bool reference = s.title.find("(reference)") != std::string::npos;
      plot += fmt::format("{}{} skip 1 using {}:{} with lines {} title {}", k ? ", \\\n     " : "",
                          k ? "''" : gnuplot_quote(log_file), time, using_y,
                          reference ? std::string("lw 1 dt 2 lc rgb '#888888'")
                                    : fmt::format("lw 1.5 lc rgb '{}'", palette[curve++ % 8]),
                          gnuplot_quote(s.title));
    }
    body += plot + "\n";
  }
  body += "unset multiplot\nset output\n";

  std::string gp;
  gp += fmt::format("# bipedsim figure '{}': {}\n# Drawn from {}; redraw from the run folder with:"
                    " gnuplot {}.gp\n",
                    figure.name, figure.title, log_file, output_stem);
  gp += "reset\nset encoding utf8\nset datafile separator ','\n";
  gp += "set grid\nset key top right box opaque\nset lmargin 12\n";
  gp += "set xlabel " + gnuplot_quote(figure.x_label) + "\n";
  // An end that is not finite is left to gnuplot's autoscale ("*").
  auto end = [](double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string("*"); };
  if (figure.x_range)
    gp += fmt::format("set xrange [{}:{}]\n", end(figure.x_range->first), end(figure.x_range->second));
  if (figure.y_range)
    gp += fmt::format("set yrange [{}:{}]\n", end(figure.y_range->first), end(figure.y_range->second));
  const int height = 60 + kPanelHeight_px * panels;
  for (const std::string& format : formats) {
    if (format == "png")
      gp += fmt::format("set terminal pngcairo size {},{} font 'DejaVu Sans,10' noenhanced\n",
                        kFigureWidth_px, height);
    else if (format == "svg")
      gp += fmt::format("set terminal svg size {},{} font 'DejaVu Sans,10' noenhanced "
                        "background '#ffffff'\n",
                        kFigureWidth_px, height);
    else
      throw std::invalid_argument("figure format " + format);
    gp += "set output " + gnuplot_quote(output_stem + "." + format) + "\n" + body;
  }
  return gp;
}

std::filesystem::path find_gnuplot() {
  return require_tool("gnuplot", "gnuplot-nox", "to draw the figures");
}

std::vector<FigureFiles> write_figures(const std::filesystem::path& run_dir,
                                       const std::vector<FigureSpec>& figures, const CsvTable& log,
                                       const std::function<void(int, int)>& on_figure) {
  const std::filesystem::path gnuplot = find_gnuplot();
  std::filesystem::create_directories(run_dir / "figures");
  std::vector<FigureFiles> files;
  std::vector<double> work;  // points drawn: gnuplot's time goes with them
  for (const FigureSpec& figure : figures) {
    const std::string stem = "figures/" + figure.name;
    FigureFiles f{figure.name, figure.title, stem + ".gp", stem + ".png", stem + ".svg",
                  stem + ".csv"};
    const CsvTable data = figure_data(figure, log, kFigureWidth_px);
    write_csv_table(run_dir / f.data, data);
    write_file_atomically(run_dir / f.script,
                          figure_script(figure, data.columns, f.data.string(), stem));
    // A stale picture must not pass for a new one when gnuplot fails.
    std::error_code ec;
    std::filesystem::remove(run_dir / f.png, ec);
    std::filesystem::remove(run_dir / f.svg, ec);
    std::size_t series = 0;
    for (const PlotPanel& panel : figure.panels) series += panel.series.size();
    work.push_back(static_cast<double>(data.rows() * std::max<std::size_t>(1, series)));
    files.push_back(f);
  }
  const auto groups =
      balanced_groups(work, std::max(1u, std::thread::hardware_concurrency()));
  const int total = static_cast<int>(figures.size());
  std::vector<std::exception_ptr> errors(groups.size());
  std::mutex report;
  int done = 0;
  {
    std::vector<std::jthread> processes;
    for (std::size_t g = 0; g < groups.size(); ++g)
      processes.emplace_back([&, g] {
        try {
          std::vector<std::filesystem::path> scripts, outputs;
          for (std::size_t k : groups[g]) {
            scripts.push_back(files[k].script);
            outputs.insert(outputs.end(), {files[k].png, files[k].svg});
          }
          run_gnuplot(gnuplot, scripts, run_dir, outputs);
          const std::lock_guard lock(report);
          done += static_cast<int>(groups[g].size());
          if (on_figure) on_figure(done, total);
        } catch (...) {
          errors[g] = std::current_exception();
        }
      });
  }  // every process has ended here
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
  if (on_figure && total == 0) on_figure(0, 0);
  return files;
}

namespace {

// Throws InputError unless [low, high] is a range: finite ends, low < high.
void check_range(double low, double high, const char* what) {
  if (!std::isfinite(low) || !std::isfinite(high) || !(low < high))
    throw InputError(fmt::format("{} {:g} to {:g} is not a range: expected finite ends, the "
                                 "first below the second",
                                 what, low, high));
}

// The rows of `table` whose `x_column` lies in [from, to] (each end optional).
CsvTable rows_within(const CsvTable& table, const std::string& x_column, const PlotRange& range) {
  if (!range.from && !range.to) return table;
  const std::vector<double>& x = table.column(x_column);
  CsvTable within(table.columns);
  for (std::size_t r = 0; r < table.rows(); ++r) {
    if ((range.from && x[r] < *range.from) || (range.to && x[r] > *range.to)) continue;
    for (std::size_t c = 0; c < table.columns.size(); ++c)
      within.values[c].push_back(table.values[c][r]);
  }
  if (within.rows() == 0)
    throw InputError(fmt::format("no row of the log has {} within {} to {}", x_column,
                                 range.from ? fmt::format("{:g}", *range.from) : "its start",
                                 range.to ? fmt::format("{:g}", *range.to) : "its end"));
  return within;
}

}  // namespace

void plot_log_columns(const std::filesystem::path& log, const std::vector<std::string>& columns,
                      const std::filesystem::path& output, const std::string& x_column,
                      const PlotRange& range) {
  if (range.from && range.to) check_range(*range.from, *range.to, "--from/--to");
  for (const auto& end : {range.from, range.to})
    if (end && !std::isfinite(*end)) throw InputError("--from and --to must be finite numbers");
  if (range.y_limits) check_range(range.y_limits->first, range.y_limits->second, "--ylim");
  const std::string format = output.extension() == ".png"   ? "png"
                             : output.extension() == ".svg" ? "svg"
                                                            : "";
  if (format.empty())
    throw InputError(SourceLocation{output.string(), 0, 0},
                     "expected an output file ending in .png or .svg");
  if (columns.empty()) throw InputError("expected at least one column to plot");
  const std::vector<std::string> header = read_csv_header(log);
  PlotPanel panel;
  std::vector<std::string> units;
  for (const std::string& column : columns) {
    if (!has_column(header, column)) {
      std::string known;
      for (const auto& h : header) known += (known.empty() ? "" : ", ") + h;
      throw InputError(SourceLocation{log.string(), 1, 0},
                       fmt::format("no column '{}'; the log has: {}", column, known));
    }
    panel.series.push_back({column, column, ""});
    const std::string unit = column_unit(column);
    if (!unit.empty() && std::find(units.begin(), units.end(), unit) == units.end())
      units.push_back(unit);
  }
  std::string unit_text;
  for (const auto& u : units) unit_text += (unit_text.empty() ? "" : ", ") + u;
  panel.y_label = unit_text.empty() ? "value" : "value (" + unit_text + ")";
  if (!has_column(header, x_column))
    throw InputError(SourceLocation{log.string(), 1, 0}, "no column '" + x_column + "'");
  const std::string x_unit = column_unit(x_column);
  FigureSpec figure{output.stem().string(), log.string(), {panel}, x_column,
                    x_unit.empty() ? x_column : x_column + " (" + x_unit + ")"};
  if (x_column == "time_s") figure.x_label = "time (s)";
  std::filesystem::path stem = std::filesystem::absolute(output);
  stem.replace_extension();
  std::filesystem::path data_path = stem, script_path = stem;
  data_path += ".csv";
  script_path += ".gp";
  std::error_code ec;
  if (std::filesystem::equivalent(data_path, log, ec))
    throw InputError(SourceLocation{output.string(), 0, 0},
                     "the plot's data would go to " + data_path.string() +
                         ", which is the log itself: name the output differently");
  std::vector<std::string> used = {x_column};
  for (const std::string& column : columns)
    if (std::find(used.begin(), used.end(), column) == used.end()) used.push_back(column);
  // Only the columns drawn are read: a sweep's table has text columns beside its numbers.
  if (range.from || range.to)
    figure.x_range = {range.from.value_or(-std::numeric_limits<double>::infinity()),
                      range.to.value_or(std::numeric_limits<double>::infinity())};
  figure.y_range = range.y_limits;
  const CsvTable data =
      figure_data(figure, rows_within(read_csv_columns(log, used), x_column, range), kFigureWidth_px);
  write_csv_table(data_path, data);
  write_file_atomically(script_path, figure_script(figure, data.columns, data_path.string(),
                                                   stem.string(), {format}));
  const std::filesystem::path gnuplot = require_tool("gnuplot", "gnuplot-nox", "to draw the plot");
  std::filesystem::remove(output, ec);
  run_gnuplot(gnuplot, {script_path}, std::filesystem::current_path(),
              {std::filesystem::absolute(output)});
}

}  // namespace bipedsim
