#include "studio/job_queue.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "studio/request_checks.hpp"

namespace bipedsim::studio {

struct JobQueue::Entry {
  std::shared_ptr<QueuedJob> job;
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

JobQueue::JobQueue(std::string what, double client_timeout_s, int at_once,
                   std::size_t max_queued)
    : what_(std::move(what)),
      at_once_(at_once),
      max_queued_(max_queued),
      client_timeout_s_(client_timeout_s) {
  if (!(client_timeout_s > 0))
    throw std::invalid_argument(fmt::format("client timeout {} s; expected > 0", client_timeout_s));
  const bool never = client_timeout_s > 1e9;  // also inf; past a duration's range
  client_timeout_ = never ? Clock::duration::max()
                          : std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(client_timeout_s));
  for (int i = 0; i < at_once; ++i) threads_.emplace_back([this] { work(); });
  if (!never) threads_.emplace_back([this] { watch_clients(); });
}

JobQueue::~JobQueue() { shutdown(); }

std::string JobQueue::submit(std::shared_ptr<QueuedJob> job) {
  auto entry = std::make_shared<Entry>();
  entry->job = std::move(job);
  std::lock_guard lock(mutex_);
  if (stopping_) throw Refusal(503, "the studio is stopping");
  if (waiting_.size() >= max_queued_)
    throw Refusal(429, fmt::format("{} {} are waiting already (at most {}; {} run at once): "
                                   "wait for one to end or cancel one", waiting_.size(), what_,
                                   max_queued_, at_once_));
  const std::string id = add_locked(entry);
  waiting_.push_back(entry);
  wake_.notify_one();
  return id;
}

std::string JobQueue::add_finished(std::shared_ptr<QueuedJob> job) {
  auto entry = std::make_shared<Entry>();
  entry->job = std::move(job);
  entry->state = RunState::done;
  std::lock_guard lock(mutex_);
  if (stopping_) throw Refusal(503, "the studio is stopping");
  return add_locked(entry);
}

// A new id for the entry, entered under it (the caller holds the mutex).
std::string JobQueue::add_locked(const std::shared_ptr<Entry>& entry) {
  std::string id;
  do id = new_token().substr(0, 16);
  while (entries_.count(id));
  entry->job->id_ = id;
  entry->last_asked = Clock::now();
  entries_[id] = entry;
  return id;
}

std::optional<JobStatus> JobQueue::status(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(id);
  if (it == entries_.end()) return std::nullopt;
  Entry& e = *it->second;
  e.last_asked = Clock::now();
  return JobStatus{e.state, e.error, e.cancel.load(), e.job};
}

bool JobQueue::cancel(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(id);
  if (it == entries_.end()) return false;
  cancel_locked(it->second, "");
  return true;
}

void JobQueue::cancel_locked(const std::shared_ptr<Entry>& entry, const std::string& why) {
  if (entry->state == RunState::done || entry->state == RunState::failed) return;
  entry->cancel.store(true);
  if (entry->cancelled_because.empty()) entry->cancelled_because = why;
  if (entry->state == RunState::queued) {
    entry->state = RunState::failed;
    entry->error = "cancelled before it started" + (why.empty() ? "" : ": " + why);
    waiting_.erase(std::remove(waiting_.begin(), waiting_.end(), entry), waiting_.end());
  }
}

void JobQueue::watch_clients() {
  const auto period = std::clamp<Clock::duration>(client_timeout_ / 4, std::chrono::milliseconds(10),
                                                  std::chrono::seconds(1));
  const std::string why = fmt::format("no client asked about it for {} s", client_timeout_s_);
  std::unique_lock lock(mutex_);
  while (!wake_watcher_.wait_for(lock, period, [this] { return stopping_; })) {
    const Clock::time_point now = Clock::now();
    for (auto& [id, entry] : entries_)
      if (now - entry->last_asked > client_timeout_) cancel_locked(entry, why);
  }
}

void JobQueue::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
    for (auto& [id, entry] : entries_) cancel_locked(entry, "the studio stopped");
    waiting_.clear();
  }
  wake_.notify_all();
  wake_watcher_.notify_all();
  for (auto& t : threads_) t.join();  // a running job stops soon, its work() returns
  threads_.clear();
}

void JobQueue::work() {
  while (true) {
    std::shared_ptr<Entry> entry;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !waiting_.empty(); });
      if (stopping_) return;
      entry = waiting_.front();
      waiting_.pop_front();
      entry->state = RunState::running;
    }
    run(*entry);
  }
}

void JobQueue::run(Entry& entry) {
  std::string error;
  try {
    error = entry.job->work(entry.cancel);
  } catch (const std::exception& e) {
    error = e.what();
    if (error.empty()) error = "failed";
  }
  std::lock_guard lock(mutex_);
  entry.state = error.empty() ? RunState::done : RunState::failed;
  const std::string& why = entry.cancelled_because;
  entry.error = !error.empty() && entry.cancel.load()
                    ? "cancelled" + (why.empty() ? "" : " (" + why + ")") + ": " + error
                    : error;
}

}  // namespace bipedsim::studio
