#pragma once
// Two numbers written "LOW,HIGH" on a command line (--rise-limits 0.1,0.9, --ylim -50,100).
#include <string>
#include <utility>

namespace bipedsim {

/// The two finite numbers of "LOW,HIGH" (spaces around each allowed). Throws InputError located
/// at `where` (the flag) that quotes the text and `example` ("0.1,0.9") when it is not that.
std::pair<double, double> parse_number_pair(const std::string& text, const std::string& where,
                                            const std::string& example);

}  // namespace bipedsim
