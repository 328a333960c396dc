// Checks of trajectory interpolation (linear and clamped cubic spline) and of the trajectory file
// reader, including one bad file per input error under tests/data/trajectories/bad/.
#include "control/trajectory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "allocation_counter.hpp"
#include "model/model.hpp"


namespace bipedsim {
namespace {

const std::string kData = std::string(BIPEDSIM_SOURCE_DIR) + "/tests/data/trajectories/";

double left_of(double t) { return std::nextafter(t, -std::numeric_limits<double>::infinity()); }

Trajectory one_column(std::vector<double> t, std::vector<double> y, Interpolation interpolation) {
  return Trajectory::from_columns({"j"}, std::move(t), {std::move(y)}, interpolation);
}

// ------------------------------------------------------------------------------------------
// Interpolation names

TEST(Interpolation, ParsesNamesAndRejectsOthers) {
  EXPECT_EQ(parse_interpolation("linear"), Interpolation::linear);
  EXPECT_EQ(parse_interpolation("spline"), Interpolation::cubic_spline);
  EXPECT_EQ(parse_interpolation("cubic_spline"), Interpolation::cubic_spline);
  EXPECT_STREQ(to_string(Interpolation::cubic_spline), "cubic_spline");
  EXPECT_EQ(parse_interpolation(to_string(Interpolation::linear)), Interpolation::linear);
  try {
    parse_interpolation("Spline");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'Spline'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 'linear'"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------------------
// Linear

TEST(TrajectoryLinear, ValuesAndSlopesAtAndBetweenKnots) {
  const Trajectory tr =
      one_column({0.0, 0.5, 1.0, 2.0}, {0.0, 0.2, 0.1, -0.1}, Interpolation::linear);
  EXPECT_EQ(tr.rows(), 4u);
  EXPECT_EQ(tr.start_time_s(), 0.0);
  EXPECT_EQ(tr.end_time_s(), 2.0);
  // At knots: the knot value exactly, the slope of the segment that starts there.
  EXPECT_EQ(tr.sample(0, 0.0).angle_rad, 0.0);
  EXPECT_NEAR(tr.sample(0, 0.0).rate_radps, 0.4, 1e-15);
  EXPECT_EQ(tr.sample(0, 0.5).angle_rad, 0.2);
  EXPECT_NEAR(tr.sample(0, 0.5).rate_radps, -0.2, 1e-15);
  EXPECT_EQ(tr.sample(0, 1.0).angle_rad, 0.1);
  EXPECT_NEAR(tr.sample(0, 1.0).rate_radps, -0.2, 1e-15);
  // Just before a knot: the slope of the segment that ends there.
  EXPECT_NEAR(tr.sample(0, left_of(0.5)).rate_radps, 0.4, 1e-15);
  EXPECT_NEAR(tr.sample(0, left_of(0.5)).angle_rad, 0.2, 1e-15);
  // Between knots.
  EXPECT_NEAR(tr.sample(0, 0.25).angle_rad, 0.1, 1e-15);
  EXPECT_NEAR(tr.sample(0, 0.75).angle_rad, 0.15, 1e-15);
  EXPECT_NEAR(tr.sample(0, 1.5).angle_rad, 0.0, 1e-15);
  EXPECT_NEAR(tr.sample(0, 1.5).rate_radps, -0.2, 1e-15);
  EXPECT_EQ(tr.acceleration(0, 0.25), 0.0);
}

TEST(TrajectoryLinear, HoldsEndValuesWithZeroRate) {
  const Trajectory tr = one_column({1.0, 2.0, 3.0}, {0.3, -0.5, 0.7}, Interpolation::linear);
  for (double t : {-100.0, 0.0, left_of(1.0)}) {
    EXPECT_EQ(tr.sample(0, t).angle_rad, 0.3) << t;
    EXPECT_EQ(tr.sample(0, t).rate_radps, 0.0) << t;
  }
  // At the last knot the hold starts (no segment starts there).
  for (double t : {3.0, 3.5, 1e9, std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(tr.sample(0, t).angle_rad, 0.7) << t;
    EXPECT_EQ(tr.sample(0, t).rate_radps, 0.0) << t;
  }
  EXPECT_NEAR(tr.sample(0, left_of(3.0)).rate_radps, 1.2, 1e-12);
}

TEST(TrajectoryLinear, ReproducesAStraightLine) {
  const Trajectory tr =
      one_column({0.0, 0.3, 0.4, 1.1, 2.0}, {1.0, 1.6, 1.8, 3.2, 5.0}, Interpolation::linear);
  for (double t = 0.0; t < 2.0; t += 0.01) {
    EXPECT_NEAR(tr.sample(0, t).angle_rad, 1.0 + 2.0 * t, 1e-14);
    EXPECT_NEAR(tr.sample(0, t).rate_radps, 2.0, 1e-12);
  }
}

TEST(Trajectory, SingleRowIsConstant) {
  for (auto interpolation : {Interpolation::linear, Interpolation::cubic_spline}) {
    const Trajectory tr = one_column({0.5}, {0.25}, interpolation);
    for (double t : {-1.0, 0.5, 2.0}) {
      EXPECT_EQ(tr.sample(0, t).angle_rad, 0.25);
      EXPECT_EQ(tr.sample(0, t).rate_radps, 0.0);
      EXPECT_EQ(tr.acceleration(0, t), 0.0);
    }
  }
}

// ------------------------------------------------------------------------------------------
// Spline

const std::vector<double> kSplineT = {0.0, 0.4, 0.5, 1.2, 2.0, 2.1, 3.0};
const std::vector<double> kSplineY = {0.1, -0.3, 0.2, 0.9, 0.4, 0.5, -0.2};

TEST(TrajectorySpline, PassesThroughTheKnots) {
  const Trajectory tr = one_column(kSplineT, kSplineY, Interpolation::cubic_spline);
  EXPECT_EQ(tr.interpolation(), Interpolation::cubic_spline);
  for (std::size_t i = 0; i < kSplineT.size(); ++i) {
    EXPECT_EQ(tr.sample(0, kSplineT[i]).angle_rad, kSplineY[i]) << i;
    if (i > 0) {
      EXPECT_NEAR(tr.sample(0, left_of(kSplineT[i])).angle_rad, kSplineY[i], 1e-12) << i;
    }
  }
}

TEST(TrajectorySpline, IsC1AndC2AtInteriorKnots) {
  const Trajectory tr = one_column(kSplineT, kSplineY, Interpolation::cubic_spline);
  for (std::size_t i = 1; i + 1 < kSplineT.size(); ++i) {
    const double t = kSplineT[i];
    // Left limit (segment i-1 at its end) and right value (segment i at its start).
    EXPECT_NEAR(tr.sample(0, left_of(t)).rate_radps, tr.sample(0, t).rate_radps, 1e-9) << i;
    EXPECT_NEAR(tr.acceleration(0, left_of(t)), tr.acceleration(0, t), 1e-9) << i;
    // The acceleration is the derivative of the rate: one-sided finite differences agree.
    const double d = 1e-6;
    const double right_fd = (tr.sample(0, t + d).rate_radps - tr.sample(0, t).rate_radps) / d;
    const double left_fd = (tr.sample(0, t).rate_radps - tr.sample(0, t - d).rate_radps) / d;
    EXPECT_NEAR(right_fd, tr.acceleration(0, t), 1e-3) << i;
    EXPECT_NEAR(left_fd, tr.acceleration(0, t), 1e-3) << i;
    EXPECT_NEAR(left_fd, right_fd, 1e-3) << i;
  }
  // Inside a segment the rate is the derivative of the angle.
  for (double t : {0.2, 0.45, 0.8, 1.7, 2.05, 2.6}) {
    const double d = 1e-6;
    const double fd = (tr.sample(0, t + d).angle_rad - tr.sample(0, t - d).angle_rad) / (2 * d);
    EXPECT_NEAR(fd, tr.sample(0, t).rate_radps, 1e-7) << t;
  }
}

TEST(TrajectorySpline, ZeroSlopeAtTheEndsJoinsTheHold) {
  const Trajectory tr = one_column(kSplineT, kSplineY, Interpolation::cubic_spline);
  EXPECT_NEAR(tr.sample(0, 0.0).rate_radps, 0.0, 1e-12);
  EXPECT_NEAR(tr.sample(0, left_of(3.0)).rate_radps, 0.0, 1e-12);
  EXPECT_EQ(tr.sample(0, 3.0).rate_radps, 0.0);
  EXPECT_EQ(tr.sample(0, -1.0).angle_rad, 0.1);
  EXPECT_EQ(tr.sample(0, -1.0).rate_radps, 0.0);
  EXPECT_EQ(tr.sample(0, 4.0).angle_rad, -0.2);
  EXPECT_EQ(tr.sample(0, 4.0).rate_radps, 0.0);
}

// The clamped spline is exact for any cubic whose end slopes match the clamp: here the
// smoothstep 3s^2 - 2s^3, whose slope is 0 at both ends, on uneven knots.
TEST(TrajectorySpline, ReproducesACubicWithZeroEndSlopes) {
  const double T = 2.0;
  auto f = [&](double t) {
    const double s = t / T;
    return 3 * s * s - 2 * s * s * s;
  };
  auto df = [&](double t) {
    const double s = t / T;
    return (6 * s - 6 * s * s) / T;
  };
  auto ddf = [&](double t) {
    const double s = t / T;
    return (6 - 12 * s) / (T * T);
  };
  const std::vector<double> t = {0.0, 0.15, 0.6, 0.7, 1.3, 1.9, 2.0};
  std::vector<double> y;
  for (double ti : t) y.push_back(f(ti));
  const Trajectory tr = one_column(t, y, Interpolation::cubic_spline);
  for (double ti = 0.0; ti < T; ti += 0.013) {
    EXPECT_NEAR(tr.sample(0, ti).angle_rad, f(ti), 1e-13) << ti;
    EXPECT_NEAR(tr.sample(0, ti).rate_radps, df(ti), 1e-12) << ti;
    EXPECT_NEAR(tr.acceleration(0, ti), ddf(ti), 1e-11) << ti;
  }
  // Two knots: the spline is exactly the smoothstep between them.
  const Trajectory two = one_column({0.0, T}, {f(0.0), f(T)}, Interpolation::cubic_spline);
  EXPECT_NEAR(two.sample(0, 0.5).angle_rad, f(0.5), 1e-15);
  EXPECT_NEAR(two.sample(0, 1.5).rate_radps, df(1.5), 1e-15);
}

// Points on a line: with zero-slope ends the spline is not the line near the ends, but the end
// effect decays by about 2 - sqrt(3) = 0.27 per knot, so far inside it is the line.
TEST(TrajectorySpline, IsAStraightLineFarFromTheEnds) {
  std::vector<double> t, y;
  for (int i = 0; i <= 60; ++i) {
    t.push_back(0.1 * i);
    y.push_back(0.5 - 0.8 * t.back());
  }
  const Trajectory tr = one_column(t, y, Interpolation::cubic_spline);
  EXPECT_NEAR(tr.sample(0, 0.0).rate_radps, 0.0, 1e-12);  // clamped, not the line's -0.8
  for (double ti = 2.0; ti <= 4.0; ti += 0.01) {
    EXPECT_NEAR(tr.sample(0, ti).angle_rad, 0.5 - 0.8 * ti, 1e-9) << ti;
    EXPECT_NEAR(tr.sample(0, ti).rate_radps, -0.8, 1e-8) << ti;
  }
  // Constant data gives an exactly constant spline.
  const Trajectory flat =
      one_column({0.0, 1.0, 1.5, 4.0}, {0.3, 0.3, 0.3, 0.3}, Interpolation::cubic_spline);
  for (double ti = -1.0; ti < 5.0; ti += 0.1) {
    EXPECT_EQ(flat.sample(0, ti).angle_rad, 0.3);
    EXPECT_EQ(flat.sample(0, ti).rate_radps, 0.0);
  }
}

// ------------------------------------------------------------------------------------------
// Columns, sample_all, NaN, bad indices, threads

TEST(Trajectory, ColumnsAndSampleAll) {
  const Trajectory tr =
      Trajectory::from_columns({"hip_l", "knee_l"}, {0.0, 1.0, 2.0},
                               {{0.0, 1.0, 0.0}, {0.5, 0.5, -0.5}}, Interpolation::cubic_spline);
  EXPECT_EQ(tr.columns(), 2);
  EXPECT_EQ(tr.column("knee_l"), 1);
  EXPECT_EQ(tr.column("ankle_l"), -1);
  EXPECT_EQ(tr.angles_rad(1)[2], -0.5);
  std::vector<TrajectorySample> out(2);
  for (double t : {-0.5, 0.0, 0.3, 1.0, 1.7, 2.0, 9.0}) {
    tr.sample_all(t, out);
    for (int c = 0; c < 2; ++c) {
      EXPECT_EQ(out[c].angle_rad, tr.sample(c, t).angle_rad);
      EXPECT_EQ(out[c].rate_radps, tr.sample(c, t).rate_radps);
    }
  }
  std::vector<TrajectorySample> wrong(3);
  EXPECT_THROW(tr.sample_all(0.0, wrong), std::invalid_argument);
  EXPECT_THROW(tr.sample(2, 0.0), std::out_of_range);
  EXPECT_THROW(tr.sample(-1, 0.0), std::out_of_range);
  const auto nan = tr.sample(0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(std::isnan(nan.angle_rad));
  EXPECT_TRUE(std::isnan(nan.rate_radps));
}

TEST(Trajectory, FromColumnsRejectsBadData) {
  auto expect_error = [](auto make, const std::string& fragment) {
    try {
      make();
      ADD_FAILURE() << "expected InputError mentioning " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const auto lin = Interpolation::linear;
  expect_error([&] { Trajectory::from_columns({}, {0.0}, {}, lin); }, "no joint columns");
  expect_error([&] { Trajectory::from_columns({"a"}, {}, {{}}, lin); }, "no rows");
  expect_error(
      [&] {
        Trajectory::from_columns({"a", "a"}, {0.0}, {{0.0}, {0.0}}, lin);
      },
      "appears twice");
  expect_error([&] { Trajectory::from_columns({""}, {0.0}, {{0.0}}, lin); }, "is empty");
  expect_error(
      [&] {
        Trajectory::from_columns({"a"}, {0.0, 0.0}, {{0.0, 1.0}}, lin);
      },
      "strictly increasing");
  expect_error(
      [&] {
        Trajectory::from_columns({"a"}, {0.0, 1.0}, {{0.0}}, lin);
      },
      "has 1 values; expected 2");
  expect_error(
      [&] {
        Trajectory::from_columns({"a"}, {0.0}, {{0.0}, {1.0}}, lin);
      },
      "expected one per joint");
  expect_error(
      [&] {
        Trajectory::from_columns({"a"}, {0.0, 1.0}, {{0.0, NAN}}, lin);
      },
      "expected a finite angle");
  expect_error(
      [&] {
        Trajectory::from_columns({"a"}, {0.0, INFINITY}, {{0.0, 1.0}}, lin);
      },
      "expected a finite time");
}

TEST(Trajectory, SamplingFromManyThreadsGivesTheSameValues) {
  std::vector<double> t, y;
  for (int i = 0; i < 1000; ++i) {
    t.push_back(0.01 * i);
    y.push_back(std::sin(0.37 * i));
  }
  const Trajectory tr = one_column(t, y, Interpolation::cubic_spline);
  std::vector<double> times;
  for (int i = 0; i < 5000; ++i) times.push_back(-0.5 + 11.0 * i / 5000.0);
  std::vector<double> serial;
  for (double ti : times) serial.push_back(tr.sample(0, ti).angle_rad);
  std::vector<std::vector<double>> results(4);
  std::vector<std::thread> threads;
  for (auto& result : results) {
    threads.emplace_back([&] {
      for (double ti : times) result.push_back(tr.sample(0, ti).angle_rad);
    });
  }
  for (auto& thread : threads) thread.join();
  for (const auto& result : results) EXPECT_EQ(result, serial);
}

TEST(Trajectory, SamplingAllocatesNothing) {
  std::vector<double> t, y;
  for (int i = 0; i < 100; ++i) {
    t.push_back(0.1 * i);
    y.push_back(std::cos(0.3 * i));
  }
  const Trajectory linear = one_column(t, y, Interpolation::linear);
  const Trajectory spline = one_column(t, y, Interpolation::cubic_spline);
  std::vector<TrajectorySample> out(1);
  double sum = 0.0;
  const long allocated = testing::allocations_of([&] {
    for (int k = 0; k < 1000; ++k) {
      const double time = -1.0 + 0.012 * k;
      sum += linear.sample(0, time).angle_rad + spline.sample(0, time).rate_radps;
      sum += spline.acceleration(0, time);
      spline.sample_all(time, out);
      sum += out[0].angle_rad;
    }
  });
  EXPECT_EQ(allocated, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

// Not timed (speed belongs to bench/): a long trajectory still samples right, checked against a
// linear-scan reference (linear) and an exact cubic (spline).
TEST(Trajectory, LongTrajectorySamplesCorrectlyAtRandomTimes) {
  const std::size_t n = 100000;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> step(0.5e-3, 1.5e-3), value(-1.0, 1.0);
  std::vector<double> t(n), y(n);
  t[0] = 0.0;
  for (std::size_t i = 1; i < n; ++i) t[i] = t[i - 1] + step(rng);
  for (auto& v : y) v = value(rng);
  const double T = t.back();
  const Trajectory linear = one_column(t, y, Interpolation::linear);

  auto reference = [&](double time) -> TrajectorySample {
    if (time < t.front()) return {y.front(), 0.0};
    if (time >= t.back()) return {y.back(), 0.0};
    std::size_t i = 0;
    while (t[i + 1] <= time) ++i;  // brute force
    const double slope = (y[i + 1] - y[i]) / (t[i + 1] - t[i]);
    return {y[i] + slope * (time - t[i]), slope};
  };
  std::uniform_real_distribution<double> when(-1.0, T + 1.0);
  std::uniform_int_distribution<std::size_t> knot(0, n - 1);
  for (int k = 0; k < 400; ++k) {
    const double time = (k % 4 == 0) ? t[knot(rng)] : when(rng);  // some exactly at knots
    const TrajectorySample got = linear.sample(0, time);
    const TrajectorySample want = reference(time);
    EXPECT_NEAR(got.angle_rad, want.angle_rad, 1e-12) << time;
    EXPECT_NEAR(got.rate_radps, want.rate_radps, 1e-9 * std::max(1.0, std::abs(want.rate_radps)))
        << time;
  }

  std::vector<double> smooth(n);
  auto f = [&](double time) {
    const double s = time / T;
    return 3 * s * s - 2 * s * s * s;
  };
  auto df = [&](double time) {
    const double s = time / T;
    return (6 * s - 6 * s * s) / T;
  };
  for (std::size_t i = 0; i < n; ++i) smooth[i] = f(t[i]);
  const Trajectory spline = one_column(t, smooth, Interpolation::cubic_spline);
  for (int k = 0; k < 2000; ++k) {
    const double time = when(rng);
    const double clamped = std::clamp(time, 0.0, T);
    EXPECT_NEAR(spline.sample(0, time).angle_rad, f(clamped), 1e-9) << time;
    EXPECT_NEAR(spline.sample(0, time).rate_radps, df(clamped), 1e-7) << time;
  }
}

// ------------------------------------------------------------------------------------------
// Files

TEST(TrajectoryFile, ReadsRadiansAndDegreesAlike) {
  const Trajectory rad = load_trajectory(kData + "good/three_joints_rad.csv");
  const Trajectory deg = load_trajectory(kData + "good/three_joints_deg.csv");  // CRLF, time_s
  ASSERT_EQ(rad.joints(), (std::vector<std::string>{"hip_l", "knee_l", "ankle_l"}));
  ASSERT_EQ(deg.joints(), rad.joints());
  EXPECT_EQ(deg.time_s(), rad.time_s());
  EXPECT_EQ(rad.interpolation(), Interpolation::linear);
  EXPECT_EQ(rad.angles_rad(1)[2], 0.6);
  // Degrees are converted exactly as value * pi / 180.
  EXPECT_EQ(deg.angles_rad(1)[2], 34.37746770784939 * std::numbers::pi / 180.0);
  for (int c = 0; c < rad.columns(); ++c) {
    for (std::size_t i = 0; i < rad.rows(); ++i) {
      EXPECT_NEAR(deg.angles_rad(c)[i], rad.angles_rad(c)[i], 1e-15);
      EXPECT_NEAR(deg.angles_rad(c)[i] * 180.0 / std::numbers::pi,
                  rad.angles_rad(c)[i] * 180.0 / std::numbers::pi, 1e-12);
    }
  }
  EXPECT_NEAR(deg.sample(0, 0.75).angle_rad, 0.15, 1e-15);
}

TEST(TrajectoryFile, InterpolationCommentIsADefaultTheCallerOverrides) {
  const std::string path = kData + "good/spline_directive.csv";
  EXPECT_EQ(load_trajectory(path).interpolation(), Interpolation::cubic_spline);
  EXPECT_EQ(load_trajectory(path, Interpolation::linear).interpolation(), Interpolation::linear);
  EXPECT_NEAR(load_trajectory(path, Interpolation::linear).sample(0, 0.5).angle_rad, 0.5, 1e-15);
  const Trajectory plain = parse_trajectory("time,a\n0,0\n1,1\n", "inline.csv");
  EXPECT_EQ(plain.interpolation(), Interpolation::linear);
  EXPECT_EQ(parse_trajectory("time,a\n0,0\n1,1\n", "inline.csv", Interpolation::cubic_spline)
                .interpolation(),
            Interpolation::cubic_spline);
}

TEST(TrajectoryFile, AcceptsCommentsBlankLinesSpacesAndSignedNumbers) {
  const Trajectory tr = parse_trajectory(
      "\xEF\xBB\xBF# made by a spreadsheet\n\n  time ,\thip_l \n# a note: not a directive\n"
      " 0 , +1.5e-1 \n\n1.0,-2.\n   \n2,.25",
      "inline.csv");
  EXPECT_EQ(tr.joints(), std::vector<std::string>{"hip_l"});
  EXPECT_EQ(tr.angles_rad(0), (std::vector<double>{0.15, -2.0, 0.25}));
}

TEST(TrajectoryFile, DirectiveKeysAreCaseInsensitive) {
  for (const std::string directive : {"# units: deg", "#Units:deg", "  # UNIT :  deg  "}) {
    const Trajectory tr = parse_trajectory(directive + "\ntime,a\n0,90\n", "inline.csv");
    EXPECT_EQ(tr.angles_rad(0)[0], 90.0 * std::numbers::pi / 180.0) << directive;
  }
  const Trajectory spline =
      parse_trajectory("# Interpolation: cubic_spline\ntime,a\n0,0\n", "inline.csv");
  EXPECT_EQ(spline.interpolation(), Interpolation::cubic_spline);
  EXPECT_THROW(parse_trajectory("# units: DEG\ntime,a\n0,0\n", "inline.csv"), InputError);
}

struct BadFile {
  std::string file;
  int line;
  int column;                          // 0: not checked
  std::vector<std::string> fragments;  // what went wrong and what was expected
};

// Names the case in ctest's listing instead of dumping its bytes.
void PrintTo(const BadFile& bad, std::ostream* os) { *os << bad.file; }

class TrajectoryBadFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(TrajectoryBadFile, NamesFileLineAndExpectation) {
  const BadFile& bad = GetParam();
  const std::string path = kData + "bad/" + bad.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const Model model = paper_biped();
  try {
    load_trajectory(path, std::nullopt, &model);
    FAIL() << "expected InputError for " << bad.file;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where().file, path);
    EXPECT_EQ(e.where().line, bad.line) << what;
    if (bad.column != 0) {
      EXPECT_EQ(e.where().column, bad.column) << what;
    }
    EXPECT_EQ(what.rfind(path + ":" + std::to_string(bad.line) + ":", 0), 0u) << what;
    EXPECT_NE(what.find("expected"), std::string::npos) << what;
    for (const auto& fragment : bad.fragments) {
      EXPECT_NE(what.find(fragment), std::string::npos)
          << "missing '" << fragment << "' in: " << what;
    }
  }
}

const std::vector<BadFile> kBadFiles = {
    BadFile{"empty.csv", 1, 0, {"no header row", "'time,<joint>,<joint>,...'"}},
    BadFile{"only_comments.csv", 3, 0, {"no header row", "expected a header"}},
    BadFile{"header_not_time.csv", 1, 1, {"'tim'", "expected 'time' or 'time_s'"}},
    BadFile{"header_only_time.csv", 1, 1, {"only a time column", "at least one joint"}},
    BadFile{"empty_header_column.csv", 1, 12, {"column 3", "expected a joint name"}},
    BadFile{"duplicate_column.csv",
            1,
            19,
            {"'hip_l' appears twice", "columns 2 and 4", "expected each joint once"}},
    BadFile{"unknown_joint.csv",
            2,
            12,
            {"'knee_x'", "model 'paper_biped'",
             "expected one of: hip_l, knee_l, ankle_l, hip_r, "
             "knee_r, ankle_r"}},
    BadFile{"missing_column.csv",
            3,
            0,
            {"3 fields", "header has 4", "column 'ankle_l'", "'time,hip_l,knee_l,ankle_l'"}},
    BadFile{"extra_field.csv",
            3,
            11,
            {"4 fields", "header has 3", "extra field '0.3'", "one value per column"}},
    BadFile{"non_numeric.csv",
            3,
            7,
            {"column 'knee_l'", "'abc' is not a number", "expected an angle in radians"}},
    BadFile{"empty_value.csv", 3, 0, {"column 'knee_l' is empty", "expected an angle"}},
    BadFile{"non_finite_nan.csv", 3, 3, {"column 'hip_l'", "'nan' is not finite", "finite number"}},
    BadFile{"non_finite_inf.csv",
            3,
            1,
            {"column 'time'", "'inf' is not finite", "expected a time in seconds"}},
    BadFile{"out_of_range.csv", 3, 3, {"'1e400'", "out of the range"}},
    BadFile{"time_repeated.csv",
            4,
            1,
            {"time 0.5 s", "previous row's time 0.5 s (line 3)", "strictly increasing"}},
    BadFile{"time_decreasing.csv",
            4,
            1,
            {"time 0.25 s", "previous row's time 0.5 s (line 3)", "strictly increasing"}},
    BadFile{"no_data_rows.csv", 2, 0, {"no data rows", "'time,hip_l,knee_l'"}},
    BadFile{"bad_units.csv", 1, 10, {"units 'grad'", "expected 'deg' or 'rad'"}},
    BadFile{"units_twice.csv", 2, 0, {"given twice", "first on line 1"}},
    BadFile{"units_after_header.csv", 2, 0, {"after the header (line 1)", "before the header"}},
    BadFile{"bad_interpolation.csv", 1, 0, {"'quadratic'", "expected 'linear', 'spline'"}}};

INSTANTIATE_TEST_SUITE_P(Errors, TrajectoryBadFile, ::testing::ValuesIn(kBadFiles),
                         [](const ::testing::TestParamInfo<BadFile>& info) {
                           std::string name = info.param.file.substr(0, info.param.file.find('.'));
                           return name;
                         });

TEST(TrajectoryFile, EveryBadFileIsTested) {
  std::vector<std::string> on_disk, tested;
  for (const auto& entry : std::filesystem::directory_iterator(kData + "bad")) {
    on_disk.push_back(entry.path().filename().string());
  }
  for (const auto& bad : kBadFiles) tested.push_back(bad.file);
  std::sort(on_disk.begin(), on_disk.end());
  std::sort(tested.begin(), tested.end());
  EXPECT_EQ(on_disk, tested) << "each file in tests/data/trajectories/bad/ needs a BadFile case";
}

TEST(TrajectoryFile, MissingFileNamesThePath) {
  const std::string path = kData + "does_not_exist.csv";
  try {
    load_trajectory(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, path);
    EXPECT_NE(std::string(e.what()).find(path + ": cannot open trajectory file"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_trajectory(kData + "good"), InputError);  // a directory
}

TEST(TrajectoryFile, InlineTextUsesTheGivenFileName) {
  try {
    parse_trajectory("time,a\n0,0\n1,x\n", "scenario.yaml#trajectory");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scenario.yaml#trajectory:3:3: ", 0), 0u) << e.what();
  }
}

// The paper's biped, as the model file describes it (or as built in code if that file is absent).
Model paper_model() {
  const std::string path = std::string(BIPEDSIM_SOURCE_DIR) + "/examples/models/paper_biped.yaml";
  return std::filesystem::exists(path) ? load_model(path) : paper_biped();
}

TEST(TrajectoryFile, ValidatesJointsAgainstThePaperBiped) {
  const Model model = paper_model();
  const Trajectory tr = load_trajectory(kData + "good/paper_biped_step.csv", std::nullopt, &model);
  EXPECT_EQ(tr.joints(), model.actuated_joint_names());
  EXPECT_NEAR(tr.sample(tr.column("knee_r"), 1.5).angle_rad, 40.0 * std::numbers::pi / 180.0,
              1e-15);
  EXPECT_NEAR(tr.sample(tr.column("hip_l"), 0.5).rate_radps, -20.0 * std::numbers::pi / 180.0,
              1e-14);
  // A column that is not an actuated joint: a body name, the floating base, the weld.
  for (const std::string column : {"knee_x", "torso", "base", "torso_weld", "x_hip"}) {
    try {
      parse_trajectory("time,hip_l," + column + "\n0,0,0\n", "t.csv", std::nullopt, &model);
      ADD_FAILURE() << column << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().line, 1);
      EXPECT_EQ(e.where().column, 12);
      EXPECT_NE(std::string(e.what()).find("'" + column + "' is not an actuated joint"),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("hip_l, knee_l, ankle_l, hip_r, knee_r, ankle_r"),
                std::string::npos)
          << e.what();
    }
  }
  // Without a model any name is accepted.
  EXPECT_NO_THROW(load_trajectory(kData + "bad/unknown_joint.csv"));
}

}  // namespace
}  // namespace bipedsim
