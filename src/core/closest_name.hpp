#pragma once
// "Did you mean ...?": the known name a mistyped one was most likely meant to be, for the
// messages of files (unknown keys) and of the command line (unknown commands and options).
#include <cstddef>
#include <span>
#include <string_view>

namespace bipedsim {

/// Levenshtein distance: the fewest insertions, deletions and substitutions from a to b.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate `name` was most likely meant to be: the nearest within 3 edits and fewer than
/// half the candidate's length (a small typo: "rn" for "run", "--kP" for "--kp"), or one that is
/// `name` with a unit added ("mass" for "mass_kg"); empty when none is.
std::string_view closest_name(std::string_view name, std::span<const std::string_view> candidates);

}  // namespace bipedsim
