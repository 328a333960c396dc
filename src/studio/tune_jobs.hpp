#pragma once
// The studio's auto-tunes as jobs (POST /api/tune/RIG/auto, docs/studio.md): each a tune request
// with "auto" run by run_tune_request on a JobQueue (at most kRunningAtOnce at once, kMaxQueued
// waiting, cancelled when nobody polls for the client timeout), its progress the search's own
// count of simulations (AutoTuneControl).
#include <optional>
#include <string>

#include "io/json.hpp"
#include "studio/job_queue.hpp"
#include "studio/tune_api.hpp"

namespace bipedsim::studio {

class TuneJobs {
 public:
  explicit TuneJobs(double client_timeout_s = kDefaultClientTimeout_s);

  /// Queues the request (its `automatic` set); returns the job's id. Refusal(429) when full.
  std::string submit(TuneRequest request);
  /// {"state", "progress": 0..1, "evaluations", "max_evaluations", "result"? (done: what
  /// POST /api/tune/RIG answers for the same request), "error"? (failed)}; nullopt for an
  /// unknown id. Each call is the client's sign of life.
  std::optional<Json> status(const std::string& id);
  bool cancel(const std::string& id) { return jobs_.cancel(id); }
  void shutdown() { jobs_.shutdown(); }

 private:
  JobQueue jobs_;
};

}  // namespace bipedsim::studio
