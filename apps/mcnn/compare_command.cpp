#include "commands.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcnn::apps {

std::function<int()> add_compare_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> folders;
    std::string out = "out/compare";
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("compare", "Compare several result folders of `mcnn run` (e.g. architectures I-IV)");
  cmd->add_option("folders", o->folders, "Result folders (each with a summary.json)")->required()->expected(1, -1);
  cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
  return [o] {
    for (const std::string& f : o->folders) {
      if (!std::filesystem::exists(f + "/summary.json")) throw std::runtime_error(fmt::format("{}: no summary.json (not a result folder of `mcnn run`)", f));
    }
    std::string script = MCNN_SOURCE_SCRIPTS "/compare.py";
    if (!std::filesystem::exists(script)) script = MCNN_INSTALLED_SCRIPTS "/compare.py";
    const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    std::string cmdline = fmt::format("'{}' '{}' '{}'", python, script, o->out);
    for (const std::string& f : o->folders) cmdline += fmt::format(" '{}'", f);
    const int rc = std::system(cmdline.c_str());
    if (rc != 0) throw std::runtime_error("compare.py failed (it needs python3 with matplotlib: scripts/install-deps --plots)");
    return 0;
  };
}

}  // namespace mcnn::apps
