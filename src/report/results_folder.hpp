#pragma once
// Results of an earlier run are not overwritten by accident: a command that writes a results
// folder first asks whether the folder already holds its files.
#include <filesystem>
#include <initializer_list>
#include <string_view>

namespace bipedsim {

/// Throws InputError when `dir` holds any of `result_files` (e.g. log.csv, summary.json for
/// `bipedsim run`) and `force` is false; the message says the folder holds `what` (default "the
/// results of an earlier run"), names the files and says how to proceed (--force, or another
/// --out). A folder that does not exist, or holds other files only (the .partial files of a run
/// that was killed, a scenario), is fine.
void check_results_folder(const std::filesystem::path& dir,
                          std::initializer_list<std::string_view> result_files, bool force,
                          std::string_view what = "the results of an earlier run");

}  // namespace bipedsim
