#pragma once
// Rows of numbers handed to a thread of its own, in order: the caller copies each row into a
// block and goes on; the thread passes every row of the full blocks to `consume`, oldest first.
// On a machine with a second core the consumer's work then costs the caller a copy per row.
// Memory stays bounded: at most kBlocksWaiting full blocks wait (the caller waits when it falls
// that far behind). The first exception `consume` throws stops the consuming and is rethrown to
// the caller by its next row() or by finish().
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

namespace bipedsim {

class BackgroundRows {
 public:
  static constexpr std::size_t kRowsPerBlock = 256;
  static constexpr std::size_t kBlocksWaiting = 4;
  using Consume = std::function<void(std::span<const double>)>;

  /// Rows of `columns` numbers (at least one), each given to `consume` on the thread.
  BackgroundRows(std::size_t columns, Consume consume);
  /// Hands over what is queued and stops the thread; an error then is dropped.
  ~BackgroundRows();
  BackgroundRows(const BackgroundRows&) = delete;
  BackgroundRows& operator=(const BackgroundRows&) = delete;

  /// Queues one row (as many numbers as `columns`; std::invalid_argument else).
  void row(std::span<const double> values);
  /// Hands over what is queued and waits until every row is consumed; rethrows an error.
  void finish();
  std::size_t columns() const { return columns_; }

 private:
  void hand_over();
  void stop();
  void work();
  void rethrow_error();

  std::size_t columns_;
  Consume consume_;  // called on the thread only
  std::vector<double> filling_;  // the caller's block, row after row
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::vector<double>> full_;   // blocks waiting for the thread, oldest first
  std::vector<std::vector<double>> spare_;  // emptied blocks, their storage kept
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace bipedsim
