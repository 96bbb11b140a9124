#pragma once
// Where the `mcnn` program finds its Python scripts and shipped experiment files: the source tree it
// was built from, else the installed share folder (share/mcnn).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mcnn::apps {

/// The path of scripts/<name> (source tree first, then share/mcnn/scripts); empty if neither exists.
std::string find_script(const std::string& name);

/// The path of examples/<relative> (source tree first, then share/mcnn/examples); empty if neither exists.
std::string find_example(const std::string& relative);

/// The path of models/<name> (source tree first, then share/mcnn/models); empty if neither exists.
std::string find_model(const std::string& name);

/// Throws std::invalid_argument "OPTION: 'PATH' is also the input 'INPUT'" when the output path names
/// the same file as one of the inputs (so that writing it would destroy what is being read).
void refuse_output_over_input(const std::string& option, const std::string& output,
                              const std::vector<std::string>& inputs);

/// `--csv none|N|all`: how many repetitions write their per-tick CSV — 0, N (≥ 0) or −1 (all);
/// nullopt for anything else.
std::optional<int> parse_csv_count(const std::string& text);

/// A CLI11 check for `--csv` (the message names what is expected).
std::string check_csv_count(const std::string& text);

/// Adds to out/manifest.json every regular file of `dir` that is new or changed since `before`
/// (a listing taken with `file_listing`): the files a report script wrote there.
using FileListing = std::map<std::string, std::filesystem::file_time_type>;
FileListing file_listing(const std::string& dir);
void add_new_files_to_manifest(const std::string& dir, const FileListing& before);

/// How a script run went: `ok()` when it ran and exited 0; otherwise `problem` says why (not found,
/// python3 missing, its exit status or signal — the script's own error went to stderr).
struct ScriptResult {
  std::string script;  ///< the path found ("" when not found)
  int exit_code = -1;  ///< its exit status (128 + signal when killed); −1 when it did not run
  std::string problem;
  bool ok() const { return exit_code == 0; }
};

/// Runs `python3 SCRIPT ARGS...` (the system Python, which has Debian's matplotlib) as a child process
/// with an argument vector — no shell, so any path is safe — inheriting stdout and stderr.
ScriptResult run_python_script(const std::string& name, const std::vector<std::string>& args);

}  // namespace mcnn::apps
