#pragma once
// InputError: a problem in a user's file or argument, told as "file:line:column: what was expected".
#include <stdexcept>
#include <string>

namespace bipedsim {

/// Where a value stands in an input file (line and column count from 1; 0 = unknown).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// "file:line:column: message", with the parts of `where` that are known: how an InputError
/// reads, and how a warning about an input names its place.
std::string located_message(const SourceLocation& where, const std::string& message);

/// Thrown for every bad input (model, scenario, trajectory, command-line value). The CLI maps it to
/// exit code 2. what() reads "file:line:column: message" (the parts that are known).
class InputError : public std::runtime_error {
 public:
  InputError(const SourceLocation& where, const std::string& message);
  explicit InputError(const std::string& message) : InputError(SourceLocation{}, message) {}

  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

}  // namespace bipedsim
