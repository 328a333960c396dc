#pragma once
// The data a figure draws: the log's columns it uses, reduced to what its pixels can show.
//
// A figure is 1000 px wide, so of the 7,621 rows of a 7.6 s walk logged at 1 kHz at most one
// pixel column's worth can be told apart. Split x into that many equal bins; in each bin, for
// every series, keep the first and the last sample and the samples of its minimum and maximum
// (the M4 reduction: Jugel et al., "M4: A Visualization-Oriented Time Series Data Aggregation",
// VLDB 2014). Lines through the kept samples cover, in every bin, exactly the range the full
// curve covers there, so every peak stays drawn, a one-sample spike included; the curve enters
// and leaves each bin where it did. Kept rows are whole log rows: every series is drawn from
// true samples. Where a series turns NaN or back (gnuplot breaks its line there), the samples
// on both sides are kept, so the gaps stay where they were.
#include <cstddef>
#include <vector>

#include "io/csv.hpp"
#include "report/figures.hpp"

namespace bipedsim {

/// Whether `x` can be binned: finite throughout and non-decreasing or non-increasing.
bool monotone(const std::vector<double>& x);

/// The rows (ascending) of the reduction above, `x` split into `bins` equal intervals over its
/// span: at most 2 + 2·series.size() a bin, plus the rows beside NaN gaps (for smooth curves
/// about 2 a bin: within a bin the extremes are mostly its ends). Every row when x is not
/// monotone or spans nothing.
std::vector<std::size_t> rows_to_draw(const std::vector<double>& x,
                                      const std::vector<std::vector<double>>& series, int bins);

/// The columns of `log` that `figure` uses — its x column first, then each column its series
/// name, once — at the rows_to_draw of its x and series (a series with a minus column is the
/// difference). Throws InputError naming a column the log lacks.
CsvTable figure_data(const FigureSpec& figure, const CsvTable& log, int bins);

}  // namespace bipedsim
