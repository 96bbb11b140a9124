// The `mcnn` command-line program: one sub-command per task (learn, demo-cross, ...).
#include "commands.hpp"

#include <fmt/format.h>

#include <exception>
#include <functional>

int main(int argc, char** argv) {
  CLI::App app{"mcnn — Modular Cerebellar-like Neural Networks for adaptive robot control"};
  app.set_version_flag("--version", std::string("mcnn ") + MCNN_VERSION_STRING);
  app.require_subcommand(1);
  const auto learn = mcnn::apps::add_learn_command(app);
  const auto demo = mcnn::apps::add_cross_demo_command(app);
  const auto replay = mcnn::apps::add_replay_command(app);
  const auto run = mcnn::apps::add_run_command(app);
  const auto compare = mcnn::apps::add_compare_command(app);
  const auto reproduce = mcnn::apps::add_reproduce_command(app);
#ifdef MCNN_HAS_RENDER
  const auto render = mcnn::apps::add_render_command(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (const CLI::App* sub : app.get_subcommands()) {
      if (sub->get_name() == "learn") return learn();
      if (sub->get_name() == "demo-cross") return demo();
      if (sub->get_name() == "replay") return replay();
      if (sub->get_name() == "run") return run();
      if (sub->get_name() == "compare") return compare();
      if (sub->get_name() == "reproduce") return reproduce();
#ifdef MCNN_HAS_RENDER
      if (sub->get_name() == "render") return render();
#endif
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "mcnn: error: {}\n", e.what());
    return 1;
  }
  return 1;
}
