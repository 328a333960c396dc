#pragma once
// CsvWriter: a CSV file written row by row (memory does not grow with the run), to a temporary
// name that commit() renames to the final one, so a file under its final name is always whole.
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace bipedsim {

class CsvWriter {
 public:
  /// Opens `<path>.partial` for writing. Throws InputError if it cannot.
  explicit CsvWriter(std::filesystem::path path);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Writes the header line; names must not contain commas, quotes or newlines.
  void header(const std::vector<std::string>& names);
  /// Writes one row of numbers in shortest round-trip form (parsing gives back the same doubles).
  void row(std::span<const double> values);
  /// Flushes, closes and renames the file to its final name. Throws InputError on failure.
  void commit();

  const std::filesystem::path& path() const { return path_; }
  std::size_t rows() const { return rows_; }

 private:
  void flush_buffer();

  std::filesystem::path path_;
  std::filesystem::path partial_path_;
  std::FILE* file_ = nullptr;
  fmt::memory_buffer buffer_;
  std::size_t columns_ = 0;
  std::size_t rows_ = 0;
};

/// Writes `text` to `<path>.partial` and renames it to `path`. Throws InputError on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace bipedsim
