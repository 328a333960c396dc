#include "model/input_file.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>

namespace bipedsim {
namespace {

std::string mebibytes(std::uintmax_t bytes) {
  return fmt::format("{:.4g} MiB", static_cast<double>(bytes) / static_cast<double>(1 << 20));
}

}  // namespace

std::string read_input_file(const std::filesystem::path& path, std::string_view what,
                            std::string_view expected, std::uintmax_t max_bytes) {
  const SourceLocation where{path.string(), 0, 0};
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status))
    throw InputError(where, fmt::format("cannot open {}: no such file (expected {})", what,
                                        expected));
  if (std::filesystem::is_directory(status))
    throw InputError(where, fmt::format("cannot open {}: it is a directory (expected {})", what,
                                        expected));
  if (std::filesystem::is_regular_file(status)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > max_bytes)
      throw InputError(where, fmt::format("{} is {} ({} bytes), more than the {} bipedsim reads "
                                          "(a limit against runaway files; expected {})",
                                          what, mebibytes(size), size, mebibytes(max_bytes),
                                          expected));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where, fmt::format("cannot open {} for reading", what));
  // Read at most one byte past the limit: a pipe or device has no size to check beforehand.
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw InputError(where, fmt::format("{} is more than the {} bipedsim reads (expected {})",
                                          what, mebibytes(max_bytes), expected));
  }
  if (in.bad()) throw InputError(where, fmt::format("cannot read {}", what));
  return text;
}

InputError yaml_input_error(const YAML::Exception& error, const std::string& file_name,
                            std::string_view prefix) {
  SourceLocation where{file_name, 0, 0};
  if (!error.mark.is_null()) {
    where.line = error.mark.line + 1;
    where.column = error.mark.column + 1;
  }
  if (dynamic_cast<const YAML::DeepRecursion*>(&error) != nullptr)
    return InputError(where, fmt::format("{}maps or lists nested too deeply (yaml-cpp stops at "
                                         "a few hundred levels; bipedsim's files need fewer "
                                         "than ten)", prefix));
  return InputError(where, fmt::format("{}{}", prefix, error.msg));
}

}  // namespace bipedsim
