#include "studio/run_queue.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "report/run_progress.hpp"
#include "scenario/runner.hpp"
#include "studio/request_checks.hpp"

namespace bipedsim::studio {

struct RunQueue::Job {
  std::string id;
  Scenario scenario;
  std::vector<Override> overrides;
  std::filesystem::path folder;
  std::atomic<bool> cancel{false};
  RunState state = RunState::queued;  // under the queue's mutex
  std::string error;
};

const char* to_string(RunState state) {
  switch (state) {
    case RunState::queued: return "queued";
    case RunState::running: return "running";
    case RunState::done: return "done";
    case RunState::failed: return "failed";
  }
  return "failed";
}

RunQueue::RunQueue() {
  for (int i = 0; i < kRunningAtOnce; ++i) workers_.emplace_back([this] { work(); });
}

RunQueue::~RunQueue() { shutdown(); }

std::string RunQueue::submit(Scenario scenario, std::vector<Override> overrides,
                             const std::filesystem::path& runs_root) {
  auto job = std::make_shared<Job>();
  job->scenario = std::move(scenario);
  job->overrides = std::move(overrides);
  std::lock_guard lock(mutex_);
  if (stopping_) throw Refusal(503, "the studio is stopping");
  if (waiting_.size() >= kMaxQueued)
    throw Refusal(429, fmt::format("{} runs are waiting already (at most {}; {} run at once): "
                                   "wait for one to end or cancel one", waiting_.size(),
                                   kMaxQueued, kRunningAtOnce));
  do job->id = new_token().substr(0, 16);
  while (jobs_.count(job->id));
  job->folder = runs_root / job->id;
  jobs_[job->id] = job;
  waiting_.push_back(job);
  wake_.notify_one();
  return job->id;
}

std::optional<RunStatus> RunQueue::status(const std::string& id) const {
  std::shared_ptr<Job> job;
  RunStatus s;
  {
    std::lock_guard lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return std::nullopt;
    job = it->second;
    s.state = job->state;
    s.error = job->error;
  }
  s.folder = job->folder;
  s.cancelled = job->cancel.load();
  if (s.state == RunState::done) {
    s.progress = 1.0;
  } else if (s.state == RunState::running) {
    const double t0 = job->scenario.initial.time_s;
    const double span = job->scenario.options.duration_s;
    const double t = last_logged_time_s(job->folder / "log.csv.partial");
    s.progress = std::isfinite(t) && span > 0 ? std::clamp((t - t0) / span, 0.0, 1.0) : 0.0;
  }
  return s;
}

bool RunQueue::cancel(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return false;
  Job& job = *it->second;
  job.cancel.store(true);
  if (job.state == RunState::queued) {
    job.state = RunState::failed;
    job.error = "cancelled before it started";
    waiting_.erase(std::remove(waiting_.begin(), waiting_.end(), it->second), waiting_.end());
  }
  return true;
}

void RunQueue::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    for (auto& [id, job] : jobs_) {
      job->cancel.store(true);
      if (job->state == RunState::queued) {
        job->state = RunState::failed;
        job->error = "cancelled: the studio stopped";
      }
    }
    waiting_.clear();
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();  // a running job stops at its next sample, files whole
  workers_.clear();
}

void RunQueue::work() {
  while (true) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !waiting_.empty(); });
      if (stopping_) return;
      job = waiting_.front();
      waiting_.pop_front();
      job->state = RunState::running;
    }
    run(*job);
  }
}

void RunQueue::run(Job& job) {
  RunState state = RunState::done;
  std::string error;
  try {
    const RunResult result = run_scenario(job.scenario, job.folder, job.overrides, {}, &job.cancel);
    if (result.sim.interrupted) {
      state = RunState::failed;
      error = "cancelled: " + result.sim.message;
    }
  } catch (const std::exception& e) {
    state = RunState::failed;
    error = e.what();
  }
  std::lock_guard lock(mutex_);
  job.state = state;
  job.error = error;
}

}  // namespace bipedsim::studio
