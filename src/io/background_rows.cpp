#include "io/background_rows.hpp"

#include <stdexcept>
#include <utility>

namespace bipedsim {

BackgroundRows::BackgroundRows(std::size_t columns, Consume consume)
    : columns_(columns), consume_(std::move(consume)) {
  if (columns_ == 0) throw std::invalid_argument("background rows need at least one column");
  filling_.reserve(kRowsPerBlock * columns_);
  thread_ = std::thread([this] { work(); });
}

BackgroundRows::~BackgroundRows() {
  try {
    if (!filling_.empty()) hand_over();
  } catch (...) {
    // The thread failed already: what it consumed stays consumed.
  }
  stop();
}

void BackgroundRows::row(std::span<const double> values) {
  if (values.size() != columns_)
    throw std::invalid_argument("a background row has the wrong number of columns");
  filling_.insert(filling_.end(), values.begin(), values.end());
  if (filling_.size() >= kRowsPerBlock * columns_) hand_over();
}

void BackgroundRows::finish() {
  if (!filling_.empty()) hand_over();
  stop();
  rethrow_error();
}

// Queues the caller's block and takes a spare one (or a new one) to fill next.
void BackgroundRows::hand_over() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return full_.size() < kBlocksWaiting || error_; });
  rethrow_error();
  full_.push_back(std::move(filling_));
  if (spare_.empty()) {
    filling_ = std::vector<double>();
    filling_.reserve(kRowsPerBlock * columns_);
  } else {
    filling_ = std::move(spare_.back());
    spare_.pop_back();
  }
  filling_.clear();
  changed_.notify_all();
}

void BackgroundRows::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

// The thread: consumes the waiting blocks in order until closed and drained. After an error it
// consumes nothing more; the error waits for the caller.
void BackgroundRows::work() {
  std::unique_lock lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return !full_.empty() || closing_; });
    if (full_.empty()) return;
    std::vector<double> block = std::move(full_.front());
    full_.erase(full_.begin());
    const bool failed = static_cast<bool>(error_);
    lock.unlock();
    std::exception_ptr error;
    if (!failed) try {
        for (std::size_t start = 0; start < block.size(); start += columns_)
          consume_(std::span<const double>(block.data() + start, columns_));
      } catch (...) {
        error = std::current_exception();
      }
    lock.lock();
    if (error) error_ = error;
    spare_.push_back(std::move(block));
    changed_.notify_all();
  }
}

void BackgroundRows::rethrow_error() {
  if (error_) std::rethrow_exception(error_);
}

}  // namespace bipedsim
