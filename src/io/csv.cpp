#include "io/csv.hpp"

#include <cerrno>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "core/input_error.hpp"

namespace bipedsim {
namespace {
constexpr std::size_t kFlushBytes = 1 << 16;

std::filesystem::path partial_name(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  p += ".partial";
  return p;
}

// Writes `value` at `out` in shortest round-trip form (std::to_chars: the shorter of fixed and
// scientific), every NaN as "nan"; returns the end. `out` has room for 32 characters.
char* write_number(char* out, double value) {
  if (std::isnan(value)) return std::copy_n("nan", 3, out);
  return std::to_chars(out, out + 32, value).ptr;
}

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path) {
  throw InputError(SourceLocation{path.string(), 0, 0}, what + ": " + std::strerror(errno));
}
}  // namespace

CsvWriter::CsvWriter(std::filesystem::path path)
    : path_(std::move(path)), partial_path_(partial_name(path_)) {
  file_ = std::fopen(partial_path_.c_str(), "wb");
  if (file_ == nullptr) fail("cannot open for writing", partial_path_);
}

CsvWriter::~CsvWriter() {
  if (file_ != nullptr) {
    // Not committed (an exception, or the caller gave up): keep what was written, under the
    // temporary name, so a half run is never mistaken for a whole one.
    flush_buffer();
    std::fclose(file_);
  }
}

void CsvWriter::header(const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].find_first_of(",\"\n\r") != std::string::npos)
      throw std::invalid_argument("CSV column name needs quoting: " + names[i]);
    if (i > 0) buffer_.push_back(',');
    buffer_.append(names[i].data(), names[i].data() + names[i].size());
  }
  buffer_.push_back('\n');
  columns_ = names.size();
}

void CsvWriter::row(std::span<const double> values) {
  if (columns_ != 0 && values.size() != columns_)
    throw std::invalid_argument("CSV row has the wrong number of columns");
  // Room for every number and separator, then written in place.
  const std::size_t start = buffer_.size();
  buffer_.resize(start + 33 * values.size() + 1);
  char* out = buffer_.data() + start;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) *out++ = ',';
    out = write_number(out, values[i]);
  }
  *out++ = '\n';
  buffer_.resize(static_cast<std::size_t>(out - buffer_.data()));
  ++rows_;
  if (buffer_.size() >= kFlushBytes) flush_buffer();
}

void CsvWriter::text_row(std::span<const std::string> cells) {
  if (columns_ != 0 && cells.size() != columns_)
    throw std::invalid_argument("CSV row has the wrong number of columns");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) buffer_.push_back(',');
    const std::string& cell = cells[i];
    if (cell.find_first_of(",\"\n\r") == std::string::npos) {
      buffer_.append(cell.data(), cell.data() + cell.size());
      continue;
    }
    buffer_.push_back('"');
    for (char c : cell) {
      if (c == '"') buffer_.push_back('"');  // a quote inside a quoted cell is doubled
      buffer_.push_back(c);
    }
    buffer_.push_back('"');
  }
  buffer_.push_back('\n');
  ++rows_;
  if (buffer_.size() >= kFlushBytes) flush_buffer();
}

std::string csv_number(double value) {
  char text[32];
  return std::string(text, write_number(text, value));
}

void CsvWriter::flush_buffer() {
  if (file_ == nullptr || buffer_.size() == 0) return;
  const std::size_t written = std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
  const bool ok = written == buffer_.size();
  buffer_.clear();
  if (!ok) fail("cannot write", partial_path_);
}

void CsvWriter::commit() {
  if (file_ == nullptr) return;
  flush_buffer();
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (closed != 0) fail("cannot write", partial_path_);
  std::error_code ec;
  std::filesystem::rename(partial_path_, path_, ec);
  if (ec)
    throw InputError(SourceLocation{path_.string(), 0, 0}, "cannot rename from " +
                                                               partial_path_.string() + ": " +
                                                               ec.message());
}

void write_csv_table(const std::filesystem::path& path, const CsvTable& table) {
  CsvWriter csv(path);
  csv.header(table.columns);
  std::vector<double> row(table.columns.size());
  for (std::size_t i = 0; i < table.rows(); ++i) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) row[c] = table.values[c][i];
    csv.row(row);
  }
  csv.commit();
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path partial = partial_name(path);
  std::FILE* file = std::fopen(partial.c_str(), "wb");
  if (file == nullptr) fail("cannot open for writing", partial);
  const bool wrote = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const bool closed = std::fclose(file) == 0;
  if (!wrote || !closed) fail("cannot write", partial);
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec)
    throw InputError(SourceLocation{path.string(), 0, 0},
                     "cannot rename from " + partial.string() + ": " + ec.message());
}

CsvTable::CsvTable(std::vector<std::string> names)
    : columns(std::move(names)), values(columns.size()) {}

void CsvTable::add_row(std::initializer_list<double> row) {
  std::size_t i = 0;
  for (double v : row) values[i++].push_back(v);
}

void CsvTable::reserve(std::size_t rows) {
  for (auto& column : values) column.reserve(rows);
}

int CsvTable::column_index(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const int index = column_index(name);
  if (index < 0) throw InputError("no column '" + name + "' in the table");
  return values[static_cast<std::size_t>(index)];
}

namespace {
std::vector<std::string> split_header(const std::string& line) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    names.push_back(line.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}
}  // namespace

std::vector<std::string> read_csv_header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open for reading", path);
  std::string line;
  if (!std::getline(in, line))
    throw InputError(SourceLocation{path.string(), 1, 0}, "empty file: expected a header line");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return split_header(line);
}

CsvTable read_csv_table(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open for reading", path);
  CsvTable table;
  std::string line;
  int line_number = 0;
  auto where = [&](int column) { return SourceLocation{path.string(), line_number, column}; };
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1) {
      table.columns = split_header(line);
      table.values.resize(table.columns.size());
      continue;
    }
    if (line.empty()) continue;
    const char* cursor = line.c_str();
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      char* end = nullptr;
      const double value = std::strtod(cursor, &end);
      const int column = static_cast<int>(cursor - line.c_str()) + 1;
      const char expected_after = c + 1 < table.columns.size() ? ',' : '\0';
      if (end == cursor || *end != expected_after)
        throw InputError(where(column),
                         fmt::format("expected {} comma-separated numbers ({}), as in the header",
                                     table.columns.size(),
                                     end == cursor ? "a field is not a number"
                                                   : "a field has extra text or the count differs"));
      table.values[c].push_back(value);
      cursor = end + (expected_after == ',' ? 1 : 0);
    }
  }
  if (line_number == 0) throw InputError(where(0), "empty file: expected a header line");
  return table;
}

namespace {

// The cells of one CSV record starting at `line` (RFC 4180: a quoted cell may hold commas,
// doubled quotes and newlines; a record that ends inside quotes goes on with the next line of
// `in`), each with its 1-based column in its line.
std::vector<std::pair<std::string, int>> record_cells(std::string line, std::istream& in,
                                                      int& line_number) {
  std::vector<std::pair<std::string, int>> cells(1, {"", 1});
  bool quoted = false;
  std::size_t line_begin = 0;  // where the physical line holding i begins
  for (std::size_t i = 0;; ++i) {
    if (i == line.size()) {
      std::string next;
      if (!quoted || !std::getline(in, next)) break;
      ++line_number;
      line_begin = line.size() + 1;
      line += '\n' + next;
    }
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back().first += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.push_back({"", static_cast<int>(i - line_begin) + 2});
    } else {
      cells.back().first += c;
    }
  }
  std::string& last = cells.back().first;
  if (!last.empty() && last.back() == '\r') last.pop_back();
  return cells;
}

}  // namespace

CsvTable read_csv_columns(const std::filesystem::path& path,
                          const std::vector<std::string>& names) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open for reading", path);
  return read_csv_columns(in, path, names);
}

CsvTable read_csv_columns(std::istream& in, const std::filesystem::path& path,
                          const std::vector<std::string>& names, CsvLines lines) {
  // A line getline ended at the end of the stream has no newline: cut, when the file grows.
  const auto cut = [&] { return lines == CsvLines::complete && in.eof(); };
  std::string line;
  int line_number = 0;
  if (!std::getline(in, line) || cut())
    throw InputError(SourceLocation{path.string(), 0, 0}, "empty file: expected a header line");
  ++line_number;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = split_header(line);
  std::vector<std::size_t> index;  // of each name in the header
  for (const std::string& name : names) {
    const auto at = std::find(header.begin(), header.end(), name);
    if (at == header.end())
      throw InputError(SourceLocation{path.string(), 1, 0}, "no column '" + name + "'");
    index.push_back(static_cast<std::size_t>(at - header.begin()));
  }
  CsvTable table(names);
  while (std::getline(in, line) && !cut()) {
    const int record_line = ++line_number;
    if (line.empty() || line == "\r") continue;
    const auto cells = record_cells(line, in, line_number);
    if (cut()) break;
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto& [cell, column] =
          index[k] < cells.size() ? cells[index[k]] : std::pair<std::string, int>{"", 0};
      char* end = nullptr;
      const double value = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0')
        throw InputError(SourceLocation{path.string(), record_line, column},
                         fmt::format("column '{}': expected a number, found '{}'", names[k], cell));
      table.values[k].push_back(value);
    }
  }
  return table;
}

}  // namespace bipedsim
