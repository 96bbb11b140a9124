#pragma once
/// @file
/// manifest.json of an output folder: the names of the files mcnn wrote there (summary.json,
/// columns.json, run_<i>.csv, the report's files). A run into a folder that has a manifest first
/// removes the files it lists, so that a reused `--out` holds no stale file of an earlier run (e.g.
/// run_2.csv beside a 2-repetition summary); files mcnn did not write are never touched.

#include <string>
#include <vector>

namespace mcnn::experiments {

/// The file names listed by dir/manifest.json (empty without one). Throws std::runtime_error naming
/// the manifest if it is not one mcnn wrote (then nothing is removed).
std::vector<std::string> read_output_manifest(const std::string& dir);

/// Removes the files dir/manifest.json lists, then the manifest. Only plain names of regular files
/// or symbolic links directly inside `dir` are removed; anything else listed is an error.
void remove_listed_outputs(const std::string& dir);

/// Writes dir/manifest.json (atomically) listing `files`: plain names of files inside `dir`.
void write_output_manifest(const std::string& dir, const std::vector<std::string>& files);

}  // namespace mcnn::experiments
