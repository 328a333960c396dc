// Dynamics speed: bipedsim's planar algorithms on the paper's biped against MuJoCo on the same
// robot (exported with export_mjcf), in the same program and on the same state.
//
// After the Google Benchmark run, a plain timed loop (best of several batches) measures each
// pair once more and prints the ratios ours/MuJoCo, e.g. `ratio forward_dynamics/mj_forward = 0.xx`.
// Pairs: forward_dynamics vs mj_forward (MuJoCo's whole forward pass, contact disabled: it also
// does bookkeeping we do not, so this is the end-to-end figure); inverse_dynamics vs mj_inverse;
// mass_matrix vs mj_kinematics + mj_comPos + mj_crb (what MuJoCo needs to form M).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <random>
#include <time.h>
#include <vector>

#include "../tests/mujoco_util.hpp"
#include "dynamics/dynamics.hpp"
#include "model/mjcf.hpp"
#include "model/model.hpp"

namespace bipedsim {
namespace {

/// The paper's biped from examples/models (the code-built twin if the file is missing), its
/// MuJoCo twin, and one random but fixed state, shared by every benchmark.
struct Fixture {
  Model model;
  testing::MjModelPtr mj;
  testing::MjDataPtr d;
  DynamicsData data;
  VecX q, qd, tau, qdd, tau_out;
  MatX mass;

  static Model load() {
    const std::string path = BIPEDSIM_SOURCE_DIR "/examples/models/paper_biped.yaml";
    return std::filesystem::exists(path) ? load_model(path) : paper_biped();
  }

  Fixture()
      : model(load()),
        mj(testing::load_mjcf_string(export_mjcf(model))),
        d(testing::make_data(mj.get())),
        data(model) {
    const int n = model.nq();
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    q.resize(n);
    qd.resize(n);
    tau = VecX::Zero(n);
    for (int i = 0; i < n; ++i) {
      const bool slide = model.links()[static_cast<size_t>(i)].kind != DofKind::hinge;
      q[i] = slide ? unit(rng) : 3.14159265358979 * unit(rng);
      qd[i] = 5.0 * unit(rng);
    }
    for (int c : model.actuated_coordinates()) tau[c] = 100.0 * unit(rng);
    qdd = VecX::Zero(n);
    tau_out = VecX::Zero(n);
    mass = MatX::Zero(n, n);
    // MuJoCo's dof order equals ours for the biped (see mjcf.hpp); map anyway.
    const std::vector<int> order = mjcf_dof_order(model);
    for (int k = 0; k < n; ++k) {
      d->qpos[k] = q[order[static_cast<size_t>(k)]];
      d->qvel[k] = qd[order[static_cast<size_t>(k)]];
      d->qfrc_applied[k] = tau[order[static_cast<size_t>(k)]];
    }
    mj_forward(mj.get(), d.get());
    forward_dynamics(model, q, qd, tau, {}, qdd, data);
  }

  void ours_forward() {
    forward_dynamics(model, q, qd, tau, {}, qdd, data);
    benchmark::DoNotOptimize(qdd.data());
    benchmark::ClobberMemory();
  }
  void ours_inverse() {
    inverse_dynamics(model, q, qd, qdd, {}, tau_out, data);
    benchmark::DoNotOptimize(tau_out.data());
    benchmark::ClobberMemory();
  }
  void ours_mass() {
    mass_matrix(model, q, mass, data);
    benchmark::DoNotOptimize(mass.data());
    benchmark::ClobberMemory();
  }
  void ours_bias() {
    bias_forces(model, q, qd, tau_out, data);
    benchmark::DoNotOptimize(tau_out.data());
    benchmark::ClobberMemory();
  }
  void mj_forward_pass() {
    mj_forward(mj.get(), d.get());
    benchmark::DoNotOptimize(d->qacc);
    benchmark::ClobberMemory();
  }
  void mj_inverse_pass() {
    // qacc holds the forward result, so mj_inverse reproduces qfrc_applied.
    mj_inverse(mj.get(), d.get());
    benchmark::DoNotOptimize(d->qfrc_inverse);
    benchmark::ClobberMemory();
  }
  void mj_mass() {
    mj_kinematics(mj.get(), d.get());
    mj_comPos(mj.get(), d.get());
    mj_crb(mj.get(), d.get());
    benchmark::DoNotOptimize(d->qM);
    benchmark::ClobberMemory();
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_bipedsim_forward_dynamics(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) f.ours_forward();
}
void BM_mujoco_mj_forward(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) f.mj_forward_pass();
}
void BM_bipedsim_inverse_dynamics(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) f.ours_inverse();
}
void BM_mujoco_mj_inverse(benchmark::State& state) {
  Fixture& f = fixture();
  f.mj_forward_pass();
  for (auto _ : state) f.mj_inverse_pass();
}
void BM_bipedsim_mass_matrix(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) f.ours_mass();
}
void BM_mujoco_kinematics_comPos_crb(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) f.mj_mass();
}
void BM_bipedsim_bias_forces(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) f.ours_bias();
}

BENCHMARK(BM_bipedsim_forward_dynamics);
BENCHMARK(BM_mujoco_mj_forward);
BENCHMARK(BM_bipedsim_inverse_dynamics);
BENCHMARK(BM_mujoco_mj_inverse);
BENCHMARK(BM_bipedsim_mass_matrix);
BENCHMARK(BM_mujoco_kinematics_comPos_crb);
BENCHMARK(BM_bipedsim_bias_forces);

/// This thread's CPU time in ns (not wall time: other programs sharing the machine would
/// inflate both sides of a ratio by different amounts).
double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

/// CPU nanoseconds per call: batches of about 20 ms, the best of seven (the least disturbed).
double ns_per_call(const std::function<void()>& call) {
  long batch = 1;
  for (;;) {  // calibrate
    const double t0 = thread_cpu_ns();
    for (long i = 0; i < batch; ++i) call();
    if (thread_cpu_ns() - t0 > 2e7) break;
    batch *= 2;
  }
  double best = 1e300;
  for (int r = 0; r < 7; ++r) {
    const double t0 = thread_cpu_ns();
    for (long i = 0; i < batch; ++i) call();
    best = std::min(best, (thread_cpu_ns() - t0) / static_cast<double>(batch));
  }
  return best;
}

void print_ratios() {
  Fixture& f = fixture();
  struct Pair {
    const char* ours_name;
    const char* mj_name;
    std::function<void()> ours, mj;
  };
  const std::vector<Pair> pairs = {
      {"forward_dynamics", "mj_forward", [&] { f.ours_forward(); }, [&] { f.mj_forward_pass(); }},
      {"inverse_dynamics", "mj_inverse", [&] { f.ours_inverse(); }, [&] { f.mj_inverse_pass(); }},
      {"mass_matrix", "mj_kinematics+mj_comPos+mj_crb", [&] { f.ours_mass(); },
       [&] { f.mj_mass(); }},
  };
  f.mj_forward_pass();  // qacc for mj_inverse; and the same state's answers should agree
  f.ours_forward();
  const std::vector<int> order = mjcf_dof_order(f.model);
  double diff = 0, scale = 1;
  for (int k = 0; k < f.model.nq(); ++k) {
    diff = std::max(diff, std::abs(f.qdd[order[static_cast<size_t>(k)]] - f.d->qacc[k]));
    scale = std::max(scale, std::abs(f.d->qacc[k]));
  }
  std::printf("\nbipedsim vs MuJoCo %d on '%s' (nq = %d), CPU time, best of 7 batches:\n", mj_version(),
              f.model.name().c_str(), f.model.nq());
  std::printf("  qdd agreement at the benchmark state: |ours - mj|inf / max(1, |mj|inf) = %.2g\n",
              diff / scale);
  for (const Pair& p : pairs) {
    const double ours = ns_per_call(p.ours), mj = ns_per_call(p.mj);
    std::printf("  %-17s %8.1f ns   %-31s %8.1f ns   ratio %s/%s = %.2f\n", p.ours_name, ours,
                p.mj_name, mj, p.ours_name, p.mj_name, ours / mj);
  }
}

}  // namespace
}  // namespace bipedsim

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  bipedsim::print_ratios();
  return 0;
}
