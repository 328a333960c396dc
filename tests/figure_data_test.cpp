// Tests of report/figure_data (the rows a figure draws) and of write_figures' processes: every
// pixel column keeps each series' lowest and highest sample (a one-sample spike survives), the
// rows stay within the bound, a non-monotone x keeps every row, NaN gaps stay where they were,
// and gnuplot's failure is reported, quoting it, whichever process it happened in. Also
// read_csv_columns, which `bipedsim plot` reads a table with text columns by, and the studio a
// log being written.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "io/csv.hpp"
#include "io/external_tool.hpp"
#include "report/figure_data.hpp"
#include "report/figures.hpp"

namespace {

namespace fs = std::filesystem;
using namespace bipedsim;

constexpr int kBins = 1000;

// The bin of x[row] as rows_to_draw's contract defines it: `bins` equal intervals over the span.
int bin_of(const std::vector<double>& x, std::size_t row, int bins) {
  const double fraction = (x[row] - x.front()) / (x.back() - x.front());
  return std::min(bins - 1, static_cast<int>(fraction * bins));
}

// Per bin, the lowest and highest finite value of y over `rows` (NaN for an empty bin).
std::vector<std::pair<double, double>> bin_ranges(const std::vector<double>& x,
                                                  const std::vector<double>& y,
                                                  const std::vector<std::size_t>& rows, int bins) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<double, double>> range(static_cast<std::size_t>(bins), {nan, nan});
  for (std::size_t row : rows) {
    if (!std::isfinite(y[row])) continue;
    auto& [lo, hi] = range[static_cast<std::size_t>(bin_of(x, row, bins))];
    lo = std::isnan(lo) ? y[row] : std::min(lo, y[row]);
    hi = std::isnan(hi) ? y[row] : std::max(hi, y[row]);
  }
  return range;
}

std::vector<std::size_t> every_row(std::size_t n) {
  std::vector<std::size_t> rows(n);
  for (std::size_t i = 0; i < n; ++i) rows[i] = i;
  return rows;
}

// A 10 s log at 10 kHz (100,001 rows, 100 a pixel column): a noisy torque with one-sample spikes
// up and down, and a smooth angle.
struct SyntheticLog {
  std::vector<double> time_s, torque_Nm, angle_rad;
  std::size_t spike_up = 54'321, spike_down = 77'777;
  SyntheticLog() {
    const std::size_t n = 100'001;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = 1e-4 * static_cast<double>(i);
      time_s.push_back(t);
      // A deterministic chatter of +-0.5 N*m over a 20 N*m swing: not smooth within a bin.
      torque_Nm.push_back(20.0 * std::sin(2.0 * t) + 0.5 * std::sin(1.7e3 * t * t));
      angle_rad.push_back(0.3 * std::cos(3.0 * t));
    }
    torque_Nm[spike_up] = 500.0;
    torque_Nm[spike_down] = -500.0;
  }
};

TEST(FigureData, EveryPixelColumnKeepsTheLowestAndHighestSampleOfEverySeries) {
  const SyntheticLog log;
  const std::vector<std::size_t> kept =
      rows_to_draw(log.time_s, {log.torque_Nm, log.angle_rad}, kBins);
  ASSERT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  EXPECT_EQ(std::adjacent_find(kept.begin(), kept.end()), kept.end()) << "a row kept twice";
  // Both spikes are single samples: they must be kept rows, with their values.
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), log.spike_up));
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), log.spike_down));
  // The ends of the curve are kept: it starts and stops where it did.
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), log.time_s.size() - 1);
  // Kept rows are a subset of the samples, so equality (not a tolerance) is the check: in every
  // bin each series reaches exactly the full data's lowest and highest value.
  for (const std::vector<double>* y : {&log.torque_Nm, &log.angle_rad}) {
    const auto full = bin_ranges(log.time_s, *y, every_row(y->size()), kBins);
    const auto drawn = bin_ranges(log.time_s, *y, kept, kBins);
    for (int b = 0; b < kBins; ++b) {
      EXPECT_EQ(drawn[std::size_t(b)].first, full[std::size_t(b)].first) << "bin " << b;
      EXPECT_EQ(drawn[std::size_t(b)].second, full[std::size_t(b)].second) << "bin " << b;
    }
  }
  // The bound: first, last and each series' min and max, per bin.
  EXPECT_LE(kept.size(), std::size_t{(2 + 2 * 2) * kBins});
  EXPECT_LT(kept.size(), log.time_s.size() / 10);
}

TEST(FigureData, OneSeriesKeepsAtMostFourRowsAPixelColumn) {
  const SyntheticLog log;
  const std::vector<std::size_t> kept = rows_to_draw(log.time_s, {log.torque_Nm}, kBins);
  EXPECT_LE(kept.size(), std::size_t{4 * kBins});
  EXPECT_GE(kept.size(), std::size_t{2 * kBins});  // every bin has samples: its first and last
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), log.spike_up));
  // A smooth curve is monotone within almost every bin: its extremes are the bin's ends, so
  // about two rows a bin (the 0.3 rad cosine turns 10 times in 10 s: a few bins more).
  const std::vector<std::size_t> smooth = rows_to_draw(log.time_s, {log.angle_rad}, kBins);
  EXPECT_LE(smooth.size(), std::size_t{2 * kBins + 20});
}

TEST(FigureData, ANonMonotoneOrNonFiniteXKeepsEveryRow) {
  std::vector<double> x, y;
  for (int i = 0; i < 20'000; ++i) {
    x.push_back(std::cos(1e-3 * i));  // goes back and forth: a path, not a time
    y.push_back(std::sin(1e-3 * i));
  }
  EXPECT_FALSE(monotone(x));
  EXPECT_EQ(rows_to_draw(x, {y}, kBins), every_row(x.size()));
  std::vector<double> decreasing(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) decreasing[i] = -static_cast<double>(i);
  EXPECT_TRUE(monotone(decreasing));
  EXPECT_LE(rows_to_draw(decreasing, {y}, kBins).size(), std::size_t{4 * kBins});
  decreasing[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(monotone(decreasing));
  EXPECT_EQ(rows_to_draw(decreasing, {y}, kBins).size(), x.size());
}

TEST(FigureData, NanGapsKeepTheSamplesOnBothSides) {
  std::vector<double> t, y;
  for (int i = 0; i < 50'000; ++i) {
    t.push_back(1e-3 * i);
    y.push_back(i >= 20'003 && i < 20'010 ? std::nan("") : std::sin(1e-3 * i));
  }
  const std::vector<std::size_t> kept = rows_to_draw(t, {y}, kBins);
  for (std::size_t row : {20'002u, 20'003u, 20'009u, 20'010u})
    EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), row)) << row;
}

TEST(FigureData, FigureDataHoldsTheColumnsItUsesOnceAndKeepsTheDifferencesExtremes) {
  const SyntheticLog synthetic;
  CsvTable log({"time_s", "unused", "a_desired_rad", "a_rad"});
  log.values = {synthetic.time_s, synthetic.time_s, synthetic.angle_rad, synthetic.angle_rad};
  log.values[3][synthetic.spike_up] += 0.25;  // a one-sample tracking error of -0.25 rad
  FigureSpec figure{"f", "t", {{"angle (rad)", {{"desired", "a_desired_rad", ""}}},
                               {"error (rad)", {{"error", "a_desired_rad", "a_rad"}}}}};
  const CsvTable data = figure_data(figure, log, kBins);
  EXPECT_EQ(data.columns, (std::vector<std::string>{"time_s", "a_desired_rad", "a_rad"}));
  ASSERT_LT(data.rows(), log.rows() / 10);
  double lowest_error = 0.0;
  for (std::size_t r = 0; r < data.rows(); ++r)
    lowest_error = std::min(lowest_error, data.values[1][r] - data.values[2][r]);
  // a - (a + 0.25) rounds twice at |a| <= 0.3: within a few 1e-17 of -0.25.
  EXPECT_NEAR(lowest_error, -0.25, 1e-15);
  figure.panels[0].series[0].column = "missing_rad";
  EXPECT_THROW(figure_data(figure, log, kBins), InputError);
}

TEST(Csv, ReadColumnsSkipsTextAndQuotedCellsAndNamesABadNumber) {
  const fs::path file =
      fs::temp_directory_path() / ("bipedsim_columns_" + std::to_string(getpid()) + ".csv");
  std::ofstream(file) << "variant,kp,completed,peak_Nm,message\n"
                         "0,200,true,49.5,\n"
                         "1,400,false,nan,\"fell, at 1.2 s: \"\"hip\"\"\nand more\"\n"
                         "2,800,true,47.25,plain\n";
  const CsvTable t = read_csv_columns(file, {"kp", "peak_Nm"});
  EXPECT_EQ(t.columns, (std::vector<std::string>{"kp", "peak_Nm"}));
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.values[0], (std::vector<double>{200, 400, 800}));
  EXPECT_TRUE(std::isnan(t.values[1][1]));
  EXPECT_EQ(t.values[1][2], 47.25);
  EXPECT_THROW(read_csv_columns(file, {"kd"}), InputError);
  try {
    read_csv_columns(file, {"completed"});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'true'"), std::string::npos) << e.what();
  }
  fs::remove(file);
}

// A file being written: CsvLines::complete leaves out a last line without its newline (here
// "3,0.12" of "3,0.125"), and a header without one is no header yet.
TEST(ReadCsvColumns, CompleteLinesOnlyLeaveOutACutLastLine) {
  std::istringstream growing("t,x\n1,0.5\n2,0.25\n3,0.12");
  const CsvTable t = read_csv_columns(growing, "log.csv.partial", {"t", "x"}, CsvLines::complete);
  EXPECT_EQ(t.values[0], (std::vector<double>{1, 2}));
  EXPECT_EQ(t.values[1], (std::vector<double>{0.5, 0.25}));
  std::istringstream whole("t,x\n1,0.5\n3,0.12");
  EXPECT_EQ(read_csv_columns(whole, "log.csv", {"x"}).values[0], (std::vector<double>{0.5, 0.12}));
  std::istringstream header_only("t,x");
  EXPECT_THROW(read_csv_columns(header_only, "p", {"t"}, CsvLines::complete), InputError);
}

// A stand-in gnuplot that fails saying so, first on PATH.
class FiguresWithFailingGnuplot : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("bipedsim_figure_data_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "bin");
    std::ofstream(dir_ / "bin" / "gnuplot") << "#!/bin/sh\necho \"line 7: no such terminal\" >&2\n"
                                               "exit 1\n";
    fs::permissions(dir_ / "bin" / "gnuplot", fs::perms::owner_all);
    const char* path = std::getenv("PATH");
    saved_path_ = path ? path : "";
    setenv("PATH", ((dir_ / "bin").string() + ":" + saved_path_).c_str(), 1);
  }
  void TearDown() override {
    setenv("PATH", saved_path_.c_str(), 1);
    fs::remove_all(dir_);
  }
  fs::path dir_;
  std::string saved_path_;
};

TEST_F(FiguresWithFailingGnuplot, ItsMessageIsQuotedAndNoPictureIsLeft) {
  CsvTable log({"time_s", "x_m"});
  for (int i = 0; i < 100; ++i) log.add_row({0.01 * i, 0.1 * i});
  std::vector<FigureSpec> figures;
  for (const char* name : {"a", "b", "c", "d", "e"})
    figures.push_back({name, name, {{"x (m)", {{"x", "x_m", ""}}}}});
  fs::create_directories(dir_ / "figures");
  std::ofstream(dir_ / "figures" / "c.png") << "a picture of an older log";
  try {
    write_figures(dir_, figures, log);
    FAIL() << "expected gnuplot's failure";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("gnuplot failed"), std::string::npos) << what;
    EXPECT_NE(what.find("line 7: no such terminal"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(dir_ / "figures" / "c.png")) << "a stale picture passes for a new one";
  // The data and the scripts are written: the user can rerun gnuplot on them.
  for (const char* name : {"a", "e"}) {
    EXPECT_TRUE(fs::exists(dir_ / "figures" / (std::string(name) + ".gp")));
    EXPECT_EQ(read_csv_table(dir_ / "figures" / (std::string(name) + ".csv")).rows(), 100u);
  }
}

}  // namespace
