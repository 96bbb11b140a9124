// The `mcnn` command-line program: one sub-command per task (learn, demo-cross, ...).
#include "commands.hpp"

#include "mcnn/io/printable.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <new>
#include <string>

#include <algorithm>
#include <exception>
#include <functional>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{"mcnn — Modular Cerebellar-like Neural Networks for adaptive robot control"};
  app.set_version_flag("--version", std::string("mcnn ") + MCNN_VERSION_STRING);
  app.require_subcommand(1);
  const auto learn = mcnn::apps::add_learn_command(app);
  const auto dataset = mcnn::apps::add_dataset_command(app);
  const auto demo = mcnn::apps::add_cross_demo_command(app);
  const auto replay = mcnn::apps::add_replay_command(app);
  const auto run = mcnn::apps::add_run_command(app);
  const auto compare = mcnn::apps::add_compare_command(app);
  const auto reproduce = mcnn::apps::add_reproduce_command(app);
#ifdef MCNN_HAS_RENDER
  const auto render = mcnn::apps::add_render_command(app);
#endif
  // A first word that is no option and no command: say so (CLI11 would say "A subcommand is required").
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> known;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      known.push_back(sub->get_name());
    if (std::find(known.begin(), known.end(), argv[1]) == known.end()) {
      fmt::print(stderr, "mcnn: unknown command '{}' (known: {}; mcnn --help lists them)\n",
                 mcnn::io::printable(argv[1]), fmt::join(known, ", "));
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  std::string command = "mcnn";
  try {
    for (const CLI::App* sub : app.get_subcommands()) {
      command = sub->get_name();
      if (sub->get_name() == "learn") return learn();
      if (sub->get_name() == "dataset") return dataset();
      if (sub->get_name() == "demo-cross") return demo();
      if (sub->get_name() == "replay") return replay();
      if (sub->get_name() == "run") return run();
      if (sub->get_name() == "compare") return compare();
      if (sub->get_name() == "reproduce") return reproduce();
#ifdef MCNN_HAS_RENDER
      if (sub->get_name() == "render") return render();
#endif
    }
  } catch (const std::bad_alloc&) {  // the sizes a file asks for are estimated when it is read: this is the machine
    fmt::print(stderr,
               "mcnn: error: out of memory in 'mcnn {}' (the machine has less free memory than this run needs; "
               "fewer --jobs, joints, repetitions or receptive fields need less)\n",
               command);
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "mcnn: error: {}\n", e.what());
    return 1;
  }
  return 1;
}
