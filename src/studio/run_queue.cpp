#include "studio/run_queue.hpp"

#include <algorithm>
#include <cmath>

#include "report/run_progress.hpp"
#include "scenario/runner.hpp"

namespace bipedsim::studio {
namespace {

// A scenario run into runs_root/ID, or (folder given) a run folder written before, whose
// scenario holds only its model.
class RunJob : public QueuedJob {
 public:
  RunJob(Scenario scenario, std::vector<Override> overrides, std::filesystem::path runs_root,
         std::filesystem::path folder = {})
      : scenario_(std::move(scenario)), overrides_(std::move(overrides)),
        runs_root_(std::move(runs_root)), folder_(std::move(folder)) {}

  std::filesystem::path folder() const { return folder_.empty() ? runs_root_ / id() : folder_; }
  const Scenario& scenario() const { return scenario_; }

  std::string work(const std::atomic<bool>& cancel) override {
    const RunResult result = run_scenario(scenario_, folder(), overrides_, {}, &cancel);
    return result.sim.interrupted ? result.sim.message : "";
  }

 private:
  Scenario scenario_;
  std::vector<Override> overrides_;
  std::filesystem::path runs_root_;
  std::filesystem::path folder_;
};

}  // namespace

RunQueue::RunQueue(double client_timeout_s) : jobs_("runs", client_timeout_s) {}

std::string RunQueue::submit(Scenario scenario, std::vector<Override> overrides,
                             const std::filesystem::path& runs_root) {
  return jobs_.submit(std::make_shared<RunJob>(std::move(scenario), std::move(overrides), runs_root));
}

std::string RunQueue::open_finished(const std::filesystem::path& folder,
                                    std::shared_ptr<const Model> model) {
  Scenario scenario;
  scenario.model = std::move(model);
  return jobs_.add_finished(std::make_shared<RunJob>(std::move(scenario), std::vector<Override>{},
                                                     std::filesystem::path{}, folder));
}

std::optional<RunStatus> RunQueue::status(const std::string& id) {
  const std::optional<JobStatus> j = jobs_.status(id);
  if (!j) return std::nullopt;
  const auto& job = static_cast<const RunJob&>(*j->job);
  RunStatus s{j->state, 0.0, j->error, job.folder(), j->cancelled, job.scenario().model};
  if (s.state == RunState::done) {
    s.progress = 1.0;
  } else if (s.state == RunState::running) {
    const double t0 = job.scenario().initial.time_s;
    const double span = job.scenario().options.duration_s;
    const double t = last_logged_time_s(s.folder / "log.csv.partial");
    s.progress = std::isfinite(t) && span > 0 ? std::clamp((t - t0) / span, 0.0, 1.0) : 0.0;
  }
  return s;
}

}  // namespace bipedsim::studio
