#pragma once
// The studio's long jobs (scenario runs, auto-tunes): at most `at_once` run at a time on the
// queue's own threads, the others wait in order; more than `max_queued` waiting is refused
// (429). A job is cancelled through the flag its work() watches, queued or running; shutdown()
// cancels every job and waits for the running ones. A job whose client is gone is cancelled the
// same way: one whose status() nobody has asked for client_timeout seconds (the page polls
// while it shows a job).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace bipedsim::studio {

inline constexpr int kRunningAtOnce = 2;
inline constexpr std::size_t kMaxQueued = 16;
inline constexpr double kDefaultClientTimeout_s = 30.0;

enum class RunState { queued, running, done, failed };
const char* to_string(RunState state);

/// One job: work() does it, stopping soon once `cancel` is true.
class QueuedJob {
 public:
  virtual ~QueuedJob() = default;
  /// Does the job: returns "" when it is done, else why it stopped (then it failed). What it
  /// throws fails it with what() as the error.
  virtual std::string work(const std::atomic<bool>& cancel) = 0;
  /// The job's id (16 hex characters), set by JobQueue::submit before work() runs.
  const std::string& id() const { return id_; }

 private:
  friend class JobQueue;
  std::string id_;
};

struct JobStatus {
  RunState state = RunState::queued;
  std::string error;  ///< failed: why; cancelled: begins "cancelled"
  bool cancelled = false;
  std::shared_ptr<QueuedJob> job;
};

class JobQueue {
 public:
  /// `what` names the jobs in refusals ("runs"); client_timeout_s > 0 (inf: never).
  JobQueue(std::string what, double client_timeout_s, int at_once = kRunningAtOnce,
           std::size_t max_queued = kMaxQueued);
  ~JobQueue();  ///< shutdown()
  JobQueue(const JobQueue&) = delete;
  JobQueue& operator=(const JobQueue&) = delete;

  /// Queues the job and returns its id. Throws Refusal(429) when max_queued jobs already
  /// wait, Refusal(503) after shutdown.
  std::string submit(std::shared_ptr<QueuedJob> job);
  /// Adds a job that is done already (its work() is never called) and returns its id: a
  /// result made elsewhere, served like the queue's own. Refusal(503) after shutdown.
  std::string add_finished(std::shared_ptr<QueuedJob> job);
  /// nullopt for an unknown id. Each call is the client's sign of life (client_timeout_s).
  std::optional<JobStatus> status(const std::string& id);
  /// Cancels a queued or running job. False for an unknown id.
  bool cancel(const std::string& id);
  /// Cancels every job, waits for the running ones to return, stops the threads.
  void shutdown();

 private:
  struct Entry;
  using Clock = std::chrono::steady_clock;
  void work();
  void run(Entry& entry);
  void watch_clients();
  void cancel_locked(const std::shared_ptr<Entry>& entry, const std::string& why);
  std::string add_locked(const std::shared_ptr<Entry>& entry);

  std::string what_;
  int at_once_;
  std::size_t max_queued_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::string, std::shared_ptr<Entry>> entries_;
  std::deque<std::shared_ptr<Entry>> waiting_;
  std::condition_variable wake_watcher_;
  bool stopping_ = false;
  double client_timeout_s_;
  Clock::duration client_timeout_;
  std::vector<std::thread> threads_;  ///< the workers and the client watcher
};

}  // namespace bipedsim::studio
