#include "studio/tune_jobs.hpp"

#include <algorithm>
#include <atomic>
#include <memory>

namespace bipedsim::studio {
namespace {

class TuneJob : public QueuedJob {
 public:
  explicit TuneJob(TuneRequest request) : request_(std::move(request)) {}

  std::string work(const std::atomic<bool>& cancel) override {
    AutoTuneControl control;
    control.cancel = &cancel;
    control.progress = [this](int done, int most) {
      most_.store(most);
      int seen = done_.load();  // calls may come from several threads, out of order
      while (seen < done && !done_.compare_exchange_weak(seen, done)) {}
    };
    result_ = run_tune_request(request_, control);
    return "";
  }
  int done() const { return done_.load(); }
  int most() const { return most_.load(); }
  /// The answer; read only once the queue says the job is done.
  const Json& result() const { return result_; }

 private:
  TuneRequest request_;
  std::atomic<int> done_{0}, most_{0};
  Json result_;
};

}  // namespace

TuneJobs::TuneJobs(double client_timeout_s) : jobs_("auto-tunes", client_timeout_s) {}

std::string TuneJobs::submit(TuneRequest request) {
  return jobs_.submit(std::make_shared<TuneJob>(std::move(request)));
}

std::optional<Json> TuneJobs::status(const std::string& id) {
  const std::optional<JobStatus> s = jobs_.status(id);
  if (!s) return std::nullopt;
  const auto& job = static_cast<const TuneJob&>(*s->job);
  const int done = job.done(), most = job.most();
  Json j{{"state", to_string(s->state)}, {"evaluations", done}, {"max_evaluations", most}};
  j["progress"] = s->state == RunState::done ? 1.0
                  : most > 0                 ? std::clamp(double(done) / most, 0.0, 1.0)
                                             : 0.0;
  if (s->state == RunState::done) j["result"] = job.result();
  if (!s->error.empty()) j["error"] = s->error;
  return j;
}

}  // namespace bipedsim::studio
