#include "shared_files.hpp"

#include "mcnn/experiments/output_manifest.hpp"

#include <fmt/format.h>

#include <spawn.h>
#include <unistd.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace mcnn::apps {

namespace {
std::string first_existing(const std::string& a, const std::string& b) {
  if (std::filesystem::exists(a)) return a;
  if (std::filesystem::exists(b)) return b;
  return {};
}
}  // namespace

std::optional<int> parse_csv_count(const std::string& text) {
  if (text == "none") return 0;
  if (text == "all") return -1;
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stoi(text);
}

std::string check_csv_count(const std::string& text) {
  return parse_csv_count(text) ? std::string()
                               : fmt::format("expected none, all or a number of repetitions (got {})", text);
}

FileListing file_listing(const std::string& dir) {
  FileListing out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_regular_file(ec)) out[entry.path().filename().string()] = entry.last_write_time(ec);
  }
  return out;
}

void add_new_files_to_manifest(const std::string& dir, const FileListing& before) {
  std::vector<std::string> files = experiments::read_output_manifest(dir);
  for (const auto& [name, time] : file_listing(dir)) {
    const auto old = before.find(name);
    if (name != "manifest.json" && (old == before.end() || old->second != time)) files.push_back(name);
  }
  experiments::write_output_manifest(dir, files);
}

std::string find_script(const std::string& name) {
  return first_existing(std::string(MCNN_SOURCE_DIR "/scripts/") + name,
                        std::string(MCNN_INSTALLED_DATA_DIR "/scripts/") + name);
}

std::string find_example(const std::string& relative) {
  return first_existing(std::string(MCNN_SOURCE_DIR "/examples/") + relative,
                        std::string(MCNN_INSTALLED_DATA_DIR "/examples/") + relative);
}

std::string find_model(const std::string& name) {
  return first_existing(std::string(MCNN_SOURCE_DIR "/models/") + name,
                        std::string(MCNN_INSTALLED_DATA_DIR "/models/") + name);
}

void refuse_output_over_input(const std::string& option, const std::string& output,
                              const std::vector<std::string>& inputs) {
  std::error_code ec;
  const auto out = std::filesystem::weakly_canonical(output, ec);
  if (ec) return;  // an output the file system cannot resolve is reported when it is written
  for (const std::string& in : inputs) {
    if (in.empty()) continue;
    const auto p = std::filesystem::weakly_canonical(in, ec);
    if (!ec && p == out)
      throw std::invalid_argument(
          fmt::format("{}: '{}' is also the input '{}'; refusing to overwrite it", option, output, in));
  }
}

ScriptResult run_python_script(const std::string& name, const std::vector<std::string>& args) {
  ScriptResult r;
  r.script = find_script(name);
  if (r.script.empty()) {
    r.problem = fmt::format("scripts/{} not found", name);
    return r;
  }
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  // An argument vector, no shell: any character in a path is passed through as it is.
  std::vector<std::string> argv_strings{python, r.script};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (err != 0) {
    r.problem =
        fmt::format("cannot start {}: {} (the reports need python3 with matplotlib: scripts/install-deps --plots)",
                    python, std::strerror(err));
    return r;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      r.problem = fmt::format("waiting for {}: {}", r.script, std::strerror(errno));
      return r;
    }
  }
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    if (r.exit_code != 0)
      r.problem = fmt::format("{} exited with status {} (its error is above)", r.script, r.exit_code);
  } else {
    r.exit_code = 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    r.problem = fmt::format("{} was stopped by a signal", r.script);
  }
  return r;
}

}  // namespace mcnn::apps
