#include "commands.hpp"
#include "shared_files.hpp"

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
  CLI::App* cmd =
      app.add_subcommand("compare", "Compare several result folders of `mcnn run` (e.g. architectures I-IV)");
  cmd->add_option("folders", o->folders, "Result folders (each with a summary.json)")->required()->expected(1, -1);
  cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
  return [o] {
    for (const std::string& f : o->folders) {
      if (!std::filesystem::exists(f + "/summary.json"))
        throw std::runtime_error(fmt::format("{}: no summary.json (not a result folder of `mcnn run`)", f));
    }
    std::vector<std::string> args{o->out};
    args.insert(args.end(), o->folders.begin(), o->folders.end());
    const ScriptResult r = run_python_script("compare.py", args);
    if (!r.ok()) throw std::runtime_error(fmt::format("compare failed: {}", r.problem));
    return 0;
  };
}

}  // namespace mcnn::apps
