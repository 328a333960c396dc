#include "report/figure_data.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace bipedsim {

bool monotone(const std::vector<double>& x) {
  bool up = true, down = true;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) return false;
    if (i > 0) {
      up = up && x[i] >= x[i - 1];
      down = down && x[i] <= x[i - 1];
    }
  }
  return up || down;
}

namespace {

// The extremes of one series within the current bin (row indices, -1 while it has no finite
// sample there).
struct BinExtremes {
  long min_row = -1, max_row = -1;
};

}  // namespace

std::vector<std::size_t> rows_to_draw(const std::vector<double>& x,
                                      const std::vector<std::vector<double>>& series, int bins) {
  const std::size_t n = x.size();
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  const double span = n > 0 ? x.back() - x.front() : 0.0;
  if (bins < 1 || n < 3 || span == 0.0 || !monotone(x)) return all;

  auto bin_of = [&](std::size_t row) {
    const double fraction = (x[row] - x.front()) / span;  // in [0, 1] either way x runs
    return std::min(bins - 1, static_cast<int>(fraction * bins));
  };
  std::vector<std::size_t> kept, bin_rows;
  std::vector<BinExtremes> extremes(series.size());
  std::size_t first = 0;
  auto close_bin = [&](std::size_t last) {
    bin_rows = {first, last};
    for (BinExtremes& e : extremes) {
      if (e.min_row >= 0)
        bin_rows.insert(bin_rows.end(), {std::size_t(e.min_row), std::size_t(e.max_row)});
      e = {};
    }
    std::sort(bin_rows.begin(), bin_rows.end());
    bin_rows.erase(std::unique(bin_rows.begin(), bin_rows.end()), bin_rows.end());
    kept.insert(kept.end(), bin_rows.begin(), bin_rows.end());
  };
  for (std::size_t row = 0; row < n; ++row) {
    if (row > 0 && bin_of(row) != bin_of(row - 1)) {
      close_bin(row - 1);
      first = row;
    }
    for (std::size_t s = 0; s < series.size(); ++s) {
      const std::vector<double>& y = series[s];
      BinExtremes& e = extremes[s];
      if (row > 0 && std::isfinite(y[row]) != std::isfinite(y[row - 1]))
        kept.insert(kept.end(), {row - 1, row});  // a gap opens or closes here
      if (!std::isfinite(y[row])) continue;
      if (e.min_row < 0 || y[row] < y[std::size_t(e.min_row)]) e.min_row = long(row);
      if (e.max_row < 0 || y[row] > y[std::size_t(e.max_row)]) e.max_row = long(row);
    }
  }
  close_bin(n - 1);
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  return kept;
}

CsvTable figure_data(const FigureSpec& figure, const CsvTable& log, int bins) {
  auto column = [&](const std::string& name) -> const std::vector<double>& {
    if (!log.has(name))
      throw InputError(fmt::format("figure '{}' needs the log column '{}', which the log lacks",
                                   figure.name, name));
    return log.column(name);
  };
  std::vector<std::string> names = {figure.x_column};
  std::vector<std::vector<double>> series;
  for (const PlotPanel& panel : figure.panels)
    for (const PlotSeries& s : panel.series) {
      std::vector<double> y = column(s.column);
      if (!s.minus_column.empty()) {
        const std::vector<double>& minus = column(s.minus_column);
        for (std::size_t i = 0; i < y.size(); ++i) y[i] -= minus[i];
      }
      series.push_back(std::move(y));
      for (const std::string* name : {&s.column, &s.minus_column})
        if (!name->empty() && std::find(names.begin(), names.end(), *name) == names.end())
          names.push_back(*name);
    }
  const std::vector<std::size_t> rows = rows_to_draw(column(figure.x_column), series, bins);
  CsvTable data(names);
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::vector<double>& from = column(names[c]);
    std::vector<double>& to = data.values[c];
    to.reserve(rows.size());
    for (std::size_t row : rows) to.push_back(from[row]);
  }
  return data;
}

}  // namespace bipedsim
