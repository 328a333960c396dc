#include "studio/run_queue.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
  // Under the queue's mutex:
  RunState state = RunState::queued;
  std::string error;
  std::string cancelled_because;  // why it was cancelled, when the studio did it
  Clock::time_point last_asked;   // submit() or the last status()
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

RunQueue::RunQueue(double client_timeout_s) : client_timeout_s_(client_timeout_s) {
  if (!(client_timeout_s > 0))
    throw std::invalid_argument(fmt::format("client timeout {} s; expected > 0", client_timeout_s));
  const bool never = client_timeout_s > 1e9;  // also inf; past a duration's range
  client_timeout_ = never ? Clock::duration::max()
                          : std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(client_timeout_s));
  for (int i = 0; i < kRunningAtOnce; ++i) workers_.emplace_back([this] { work(); });
  if (!never) workers_.emplace_back([this] { watch_clients(); });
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
  job->folder = runs_root / add_locked(job);
  waiting_.push_back(job);
  wake_.notify_one();
  return job->id;
}

std::string RunQueue::add_locked(const std::shared_ptr<Job>& job) {
  do job->id = new_token().substr(0, 16);
  while (jobs_.count(job->id));
  job->last_asked = Clock::now();
  jobs_[job->id] = job;
  return job->id;
}

std::string RunQueue::open_finished(const std::filesystem::path& folder,
                                    std::shared_ptr<const Model> model) {
  auto job = std::make_shared<Job>();
  job->scenario.model = std::move(model);
  job->folder = folder;
  job->state = RunState::done;
  std::lock_guard lock(mutex_);
  if (stopping_) throw Refusal(503, "the studio is stopping");
  return add_locked(job);
}

std::optional<RunStatus> RunQueue::status(const std::string& id) {
  std::shared_ptr<Job> job;
  RunStatus s;
  {
    std::lock_guard lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return std::nullopt;
    job = it->second;
    job->last_asked = Clock::now();
    s.state = job->state;
    s.error = job->error;
  }
  s.folder = job->folder;
  s.cancelled = job->cancel.load();
  s.model = job->scenario.model;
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
  cancel_locked(it->second, "");
  return true;
}

void RunQueue::cancel_locked(const std::shared_ptr<Job>& job, const std::string& why) {
  if (job->state == RunState::done || job->state == RunState::failed) return;
  job->cancel.store(true);
  if (job->cancelled_because.empty()) job->cancelled_because = why;
  if (job->state == RunState::queued) {
    job->state = RunState::failed;
    job->error = "cancelled before it started" + (why.empty() ? "" : ": " + why);
    waiting_.erase(std::remove(waiting_.begin(), waiting_.end(), job), waiting_.end());
  }
}

void RunQueue::watch_clients() {
  const auto period = std::clamp<Clock::duration>(client_timeout_ / 4, std::chrono::milliseconds(10),
                                                  std::chrono::seconds(1));
  const std::string why = fmt::format("no client asked about it for {} s", client_timeout_s_);
  std::unique_lock lock(mutex_);
  while (!wake_watcher_.wait_for(lock, period, [this] { return stopping_; })) {
    const Clock::time_point now = Clock::now();
    for (auto& [id, job] : jobs_)
      if (now - job->last_asked > client_timeout_) cancel_locked(job, why);
  }
}

void RunQueue::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    for (auto& [id, job] : jobs_) cancel_locked(job, "the studio stopped");
    waiting_.clear();
  }
  wake_.notify_all();
  wake_watcher_.notify_all();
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
      error = result.sim.message;
    }
  } catch (const std::exception& e) {
    state = RunState::failed;
    error = e.what();
  }
  std::lock_guard lock(mutex_);
  job.state = state;
  const std::string& why = job.cancelled_because;
  job.error = state == RunState::failed && job.cancel.load()
                  ? "cancelled" + (why.empty() ? "" : " (" + why + ")") + ": " + error
                  : error;
}

}  // namespace bipedsim::studio
