#include "shared_files.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>

namespace mcnn::apps {

namespace {
std::string first_existing(const std::string& a, const std::string& b) {
  if (std::filesystem::exists(a)) return a;
  if (std::filesystem::exists(b)) return b;
  return {};
}
}  // namespace

std::string find_script(const std::string& name) {
  return first_existing(std::string(MCNN_SOURCE_DIR "/scripts/") + name,
                        std::string(MCNN_INSTALLED_DATA_DIR "/scripts/") + name);
}

std::string find_example(const std::string& relative) {
  return first_existing(std::string(MCNN_SOURCE_DIR "/examples/") + relative,
                        std::string(MCNN_INSTALLED_DATA_DIR "/examples/") + relative);
}

int run_python_script(const std::string& name, const std::vector<std::string>& args) {
  const std::string script = find_script(name);
  if (script.empty()) return -1;
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::string cmd = fmt::format("'{}' '{}'", python, script);
  for (const std::string& a : args) cmd += fmt::format(" '{}'", a);
  return std::system(cmd.c_str());
}

}  // namespace mcnn::apps
