#include "core/number_pair.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace bipedsim {

std::pair<double, double> parse_number_pair(const std::string& text, const std::string& where,
                                            const std::string& example) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
    throw InputError(SourceLocation{where, 0, 0},
                     fmt::format("'{}': expected two numbers LOW,HIGH such as {}", text, example));
  auto number = [&](std::string item) {
    const std::size_t first = item.find_first_not_of(" \t");
    const std::size_t last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? std::string() : item.substr(first, last - first + 1);
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || errno == ERANGE || !std::isfinite(v))
      throw InputError(SourceLocation{where, 0, 0},
                       fmt::format("'{}' is not a number; expected LOW,HIGH such as {}", item, example));
    return v;
  };
  return {number(text.substr(0, comma)), number(text.substr(comma + 1))};
}

}  // namespace bipedsim
