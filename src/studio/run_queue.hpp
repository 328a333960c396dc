#pragma once
// The studio's scenario runs: each a job (job_queue.hpp) run by run_scenario (the function
// `bipedsim run` calls) into its own folder, log.csv and summary.json as the command writes
// them. A run is cancelled through run_scenario's interrupt flag, so its files are written
// whole up to where it stopped; so is one whose client is gone (nobody asked its status for
// client_timeout seconds).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "studio/job_queue.hpp"

namespace bipedsim::studio {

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
  bool cancel(const std::string& id) { return jobs_.cancel(id); }
  /// Cancels every run, waits for the running ones to finish writing, stops the workers.
  void shutdown() { jobs_.shutdown(); }

 private:
  JobQueue jobs_;
};

}  // namespace bipedsim::studio
