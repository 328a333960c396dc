#pragma once
// The studio's scenario runs: each a job run by run_scenario (the function `bipedsim run` calls)
// into its own folder, log.csv and summary.json as the command writes them. At most
// kRunningAtOnce run at a time, the others wait in order; more than kMaxQueued waiting is
// refused (429). A run is cancelled through run_scenario's interrupt flag, so its files are
// written whole up to where it stopped; shutdown() cancels every run and waits for them.
// A run whose client is gone is cancelled the same way: one whose status() nobody has asked
// for client_timeout seconds (queued or running; the page polls while it shows a run).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "scenario/scenario.hpp"

namespace bipedsim::studio {

inline constexpr int kRunningAtOnce = 2;
inline constexpr std::size_t kMaxQueued = 16;
inline constexpr double kDefaultClientTimeout_s = 30.0;

enum class RunState { queued, running, done, failed };
const char* to_string(RunState state);

/// What GET /api/runs/ID says.
struct RunStatus {
  RunState state = RunState::queued;
  double progress = 0.0;  ///< 0..1: simulated time over the scenario's duration
  std::string error;      ///< failed: why (the library's message); empty otherwise
  std::filesystem::path folder;
  bool cancelled = false;
  std::shared_ptr<const Model> model;  ///< the robot that runs (its frames are drawn of it)
};

class RunQueue {
 public:
  /// client_timeout_s: a run not asked about for this long is cancelled (> 0; inf: never).
  explicit RunQueue(double client_timeout_s = kDefaultClientTimeout_s);
  ~RunQueue();  ///< shutdown()
  RunQueue(const RunQueue&) = delete;
  RunQueue& operator=(const RunQueue&) = delete;

  /// Queues a loaded scenario to run into runs_root/ID (made when it starts); returns ID (16
  /// hex characters). Throws Refusal(429) when kMaxQueued runs already wait, Refusal(503) after
  /// shutdown.
  std::string submit(Scenario scenario, std::vector<Override> overrides,
                     const std::filesystem::path& runs_root);
  /// A run folder that `bipedsim run` (or the studio) wrote, as a finished run (state done) of
  /// `model`: its summary, log and frames are served like a run's. Never cancelled.
  std::string open_finished(const std::filesystem::path& folder, std::shared_ptr<const Model> model);
  /// nullopt for an unknown id. Each call is the client's sign of life (client_timeout_s).
  std::optional<RunStatus> status(const std::string& id);
  /// Cancels a queued or running run (a running one stops at its next output sample and keeps
  /// its files, summary.json saying interrupted: true). False for an unknown id.
  bool cancel(const std::string& id);
  /// Cancels every run, waits for the running ones to finish writing, stops the workers.
  void shutdown();

 private:
  struct Job;
  using Clock = std::chrono::steady_clock;
  void work();
  void run(Job& job);
  void watch_clients();
  void cancel_locked(const std::shared_ptr<Job>& job, const std::string& why);
  std::string add_locked(const std::shared_ptr<Job>& job);

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::deque<std::shared_ptr<Job>> waiting_;
  std::condition_variable wake_watcher_;
  bool stopping_ = false;
  double client_timeout_s_;
  Clock::duration client_timeout_;
  std::vector<std::thread> workers_;  ///< and the client watcher
};

}  // namespace bipedsim::studio
