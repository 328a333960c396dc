#pragma once
// The command line's names of the library's fields: analysis locates a bad value at the field
// of the options it was given (SourceLocation "max_evaluations", "ranges KEY=1:2"); the commands
// that call it say the flag the user typed ("--max-evals", "--vary KEY=1:2").
#include <functional>
#include <string>

#include "core/input_error.hpp"

namespace bipedsim {

/// `e` located at the flag of the field it names: the location's first word, when it is a
/// field of the table in flag_names.cpp (and no line is given), becomes the flag; anything else
/// is left as it is.
InputError with_flag_name(const InputError& e);

/// with_flag_name, and the fields of the table that the message names (those with an
/// underscore: "step_length_m", never a plain word) said as their flags too; for a command whose
/// every field is a flag of its own (gait: "a smaller step_length_m" -> "a smaller --step-length").
InputError with_flag_names(const InputError& e);

/// `action`, with every InputError it throws rethrown by with_flag_name (in_messages: by
/// with_flag_names).
std::function<int()> speaking_flags(std::function<int()> action, bool in_messages = false);

}  // namespace bipedsim
