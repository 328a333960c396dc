#include "io/gnuplot.hpp"

#include <algorithm>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "io/external_tool.hpp"

namespace bipedsim {

std::string gnuplot_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

void run_gnuplot(const std::filesystem::path& gnuplot,
                 const std::vector<std::filesystem::path>& scripts,
                 const std::filesystem::path& working_dir,
                 const std::vector<std::filesystem::path>& outputs) {
  std::filesystem::path log = working_dir / scripts.front();
  log += ".log";
  std::vector<std::string> argv = {gnuplot.string()};
  for (const auto& script : scripts) argv.push_back(script.string());
  const int status = run_program(argv, working_dir, log);
  std::string missing;
  std::error_code ec;
  for (const auto& out : outputs)
    if (!std::filesystem::exists(working_dir / out, ec)) missing.append(" ").append(out.string());
  const std::string said = file_tail(log);
  std::filesystem::remove(log, ec);
  if (status != 0 || !missing.empty())
    throw std::runtime_error(fmt::format("gnuplot failed in {} (exit status {}{}): {}",
                                         working_dir.string(), status,
                                         missing.empty() ? "" : "; not written:" + missing, said));
}

namespace {

// The script of write_plot: one panel a line of `panels`, drawn from `csv` into `png`.
std::string plot_script(const std::filesystem::path& script, const std::filesystem::path& csv,
                        const std::filesystem::path& png, const CsvTable& table,
                        const std::string& title,
                        const std::vector<std::vector<std::string>>& panels, bool log_x) {
  const std::string csv_abs = std::filesystem::absolute(csv).string();
  const std::size_t rows_of_panels = std::max<std::size_t>(1, panels.size());
  std::string gp;
  gp += "# gnuplot script written by bipedsim: gnuplot " + script.filename().string() + "\n";
  gp += "set datafile separator ','\n";
  gp += fmt::format("set terminal png size 1000,{}\n", 120 + 320 * rows_of_panels);
  gp += "set output " + gnuplot_quote(std::filesystem::absolute(png).string()) + "\n";
  gp += "set termoption noenhanced\nset key autotitle columnhead\nset grid\n";
  if (log_x) gp += "set logscale x\n";
  gp += fmt::format("set multiplot layout {},1 title {}\n", rows_of_panels, gnuplot_quote(title));
  for (const auto& panel : panels) {
    gp += "set xlabel " + gnuplot_quote(table.columns.front()) + "\n";
    std::string plot = "plot ";
    for (std::size_t k = 0; k < panel.size(); ++k) {
      const int index = table.column_index(panel[k]);
      if (index < 0) throw std::invalid_argument("plot column " + panel[k]);
      plot += fmt::format("{}{} using 1:{} with lines lw 2", k ? ", " : "",
                          k ? "''" : gnuplot_quote(csv_abs), index + 1);
    }
    gp += plot + "\n";
  }
  gp += "unset multiplot\n";
  return gp;
}

}  // namespace

PlotFiles write_plot(const std::filesystem::path& file, const CsvTable& table,
                     const std::string& title, const std::vector<std::vector<std::string>>& panels,
                     bool log_x) {
  std::filesystem::path stem = file;
  const std::string ext = stem.extension().string();
  if (ext == ".png" || ext == ".csv" || ext == ".gp" || ext == ".svg") stem.replace_extension();
  if (stem.filename().empty())
    throw InputError(SourceLocation{file.string(), 0, 0}, "expected a file name for the plot");
  PlotFiles files;
  files.csv = stem;
  files.csv += ".csv";
  files.script = stem;
  files.script += ".gp";
  std::filesystem::path png = stem;
  png += ".png";

  write_csv_table(files.csv, table);
  write_file_atomically(files.script,
                        plot_script(files.script, files.csv, png, table, title, panels, log_x));
  const auto gnuplot = find_on_path("gnuplot");
  if (!gnuplot) {
    files.note = "gnuplot not found on PATH: wrote the CSV and the gnuplot script only (install "
                 "gnuplot, e.g. the Debian package gnuplot-nox, and run 'gnuplot " +
                 files.script.string() + "' for the PNG)";
    return files;
  }
  try {
    run_gnuplot(*gnuplot, {std::filesystem::absolute(files.script)},
                std::filesystem::current_path(), {std::filesystem::absolute(png)});
    files.png = png;
  } catch (const std::runtime_error& e) {
    files.note = fmt::format("{}; the CSV and the script are written", e.what());
  }
  return files;
}

}  // namespace bipedsim
