#pragma once
// CsvWriter: a CSV file written row by row (memory does not grow with the run), to a temporary
// name that commit() renames to the final one, so a file under its final name is always whole.
// read_csv_table: such a file (a header line, then rows of numbers) read back into columns.
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <iosfwd>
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
  /// Writes one row of text cells; a cell holding a comma, a quote or a newline is quoted
  /// (RFC 4180). Numbers among them, formatted by csv_number, read as row() writes them.
  void text_row(std::span<const std::string> cells);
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

/// A number as CsvWriter::row writes it: shortest round-trip form, "nan", "inf".
std::string csv_number(double value);

/// A numeric CSV file in memory: the header's names and one vector of values per column.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  ///< values[column][row]

  CsvTable() = default;
  /// The named columns, no rows yet.
  explicit CsvTable(std::vector<std::string> names);
  /// Appends one row: a value a column, in the columns' order.
  void add_row(std::initializer_list<double> row);
  /// Room for `rows` rows in every column (no reallocation while they are added).
  void reserve(std::size_t rows);

  std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
  /// Index of a column by name, -1 when absent.
  int column_index(const std::string& name) const;
  bool has(const std::string& name) const { return column_index(name) >= 0; }
  /// The values of a named column. Throws InputError naming the column when it is absent.
  const std::vector<double>& column(const std::string& name) const;
};

/// The column names on a CSV file's first line. Throws InputError when it cannot be read.
std::vector<std::string> read_csv_header(const std::filesystem::path& path);

/// Reads a CSV file written by CsvWriter (numbers as C's strtod reads them, "nan" included).
/// Throws InputError naming the file and line of the first malformed line.
CsvTable read_csv_table(const std::filesystem::path& path);

/// The named columns of a CSV file with a header line, read as numbers as read_csv_table reads
/// them; the other columns are skipped whatever they hold (text, RFC 4180 quoted cells, as
/// CsvWriter::text_row writes them). Throws InputError for a name the header lacks, or naming
/// the file, line and column of a named cell that is not a number.
CsvTable read_csv_columns(const std::filesystem::path& path, const std::vector<std::string>& names);

/// Which lines read_csv_columns reads: all, or only those a newline ends (a file being written,
/// such as a CsvWriter's <path>.partial, whose last line may be cut short).
enum class CsvLines { all, complete };
/// The same from a stream; `path` names the file in messages.
CsvTable read_csv_columns(std::istream& in, const std::filesystem::path& path,
                          const std::vector<std::string>& names, CsvLines lines = CsvLines::all);

/// Writes `table` (header and rows, as CsvWriter writes them) to `path`, through `<path>.partial`.
/// Throws InputError on failure.
void write_csv_table(const std::filesystem::path& path, const CsvTable& table);

/// Writes `text` to `<path>.partial` and renames it to `path`. Throws InputError on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace bipedsim
