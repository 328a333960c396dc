#pragma once
// A CSV log written on a thread of its own: the simulation loop copies each row's numbers into a
// block and goes on; the thread formats full blocks (shortest round-trip text, CsvWriter::row)
// and writes them. On a machine with a second core the log then costs the loop a copy per row.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <filesystem>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "io/csv.hpp"

namespace bipedsim {

class BackgroundCsvWriter {
 public:
  /// Rows a block holds; at most kBlocksWaiting full blocks wait for the thread (the caller
  /// waits when it falls that far behind), so memory stays bounded whatever the run's length.
  static constexpr std::size_t kRowsPerBlock = 256;
  static constexpr std::size_t kBlocksWaiting = 4;

  /// Opens `<path>.partial` and writes the header (CsvWriter's contract; at least one name);
  /// starts the thread.
  BackgroundCsvWriter(std::filesystem::path path, const std::vector<std::string>& header);
  /// Writes the rows queued and stops the thread. Without commit() the file stays under its
  /// partial name, as CsvWriter's.
  ~BackgroundCsvWriter();
  BackgroundCsvWriter(const BackgroundCsvWriter&) = delete;
  BackgroundCsvWriter& operator=(const BackgroundCsvWriter&) = delete;

  /// Queues one row (as many numbers as the header has names; std::invalid_argument else).
  /// Rethrows an error the thread met in writing.
  void row(std::span<const double> values);
  /// Writes what is queued, waits for the thread, then commits (CsvWriter::commit). Rethrows an
  /// error the thread met.
  void commit();
  const std::filesystem::path& path() const { return writer_.path(); }

 private:
  void hand_over();
  void stop();
  void work();
  void rethrow_error();

  CsvWriter writer_;  // the thread's alone until it is joined
  std::size_t columns_;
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
