#include "core/input_error.hpp"

namespace bipedsim {

std::string located_message(const SourceLocation& where, const std::string& message) {
  std::string text;
  if (!where.file.empty()) text += where.file + ":";
  if (where.line > 0) text += std::to_string(where.line) + ":";
  if (where.line > 0 && where.column > 0) text += std::to_string(where.column) + ":";
  if (!text.empty()) text += " ";
  return text + message;
}

InputError::InputError(const SourceLocation& where, const std::string& message)
    : std::runtime_error(located_message(where, message)), where_(where), message_(message) {}

}  // namespace bipedsim
