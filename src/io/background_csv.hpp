#pragma once
// A CSV log written on a thread of its own: the simulation loop copies each row's numbers into a
// block and goes on; the thread formats full blocks (shortest round-trip text, CsvWriter::row)
// and writes them. On a machine with a second core the log then costs the loop a copy per row.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "io/background_rows.hpp"
#include "io/csv.hpp"

namespace bipedsim {

class BackgroundCsvWriter {
 public:
  /// Opens `<path>.partial` and writes the header (CsvWriter's contract; at least one name);
  /// starts the thread (BackgroundRows: bounded blocks of rows).
  BackgroundCsvWriter(std::filesystem::path path, const std::vector<std::string>& header);
  /// Writes the rows queued and stops the thread. Without commit() the file stays under its
  /// partial name, as CsvWriter's.
  ~BackgroundCsvWriter() = default;
  BackgroundCsvWriter(const BackgroundCsvWriter&) = delete;
  BackgroundCsvWriter& operator=(const BackgroundCsvWriter&) = delete;

  /// Queues one row (as many numbers as the header has names; std::invalid_argument else).
  /// Rethrows an error the thread met in writing.
  void row(std::span<const double> values) { rows_.row(values); }
  /// Writes what is queued, waits for the thread, then commits (CsvWriter::commit). Rethrows an
  /// error the thread met.
  void commit();
  const std::filesystem::path& path() const { return writer_.path(); }

 private:
  CsvWriter writer_;    // the thread's alone until it is stopped
  BackgroundRows rows_;  // after writer_: stopped before it is closed
};

}  // namespace bipedsim
