#include "commands.hpp"
#include "shared_files.hpp"

#include "mcnn/cerebellum/circuit_config_yaml.hpp"
#include "mcnn/cerebellum/replay.hpp"

#include <fmt/format.h>

#include <memory>
#include <string>

namespace mcnn::apps {

namespace {
struct ReplayOptions {
  std::string config, input, output;
};
}  // namespace

std::function<int()> add_replay_command(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Drive one cerebellar circuit from a recorded stream and write every internal signal");
  cmd->add_option("--config", o->config, "Circuit configuration (YAML)")->required();
  cmd->add_option("--input", o->input, "Stream CSV: mf1..mfD, teach1..teachN, e1_1..eN_C[, pf1..pfN]")->required();
  cmd->add_option("--output", o->output, "Output CSV: dcn1..dcnN and <signal>_<n>_<c> per tick")->required();
  return [o] {
    const cerebellum::CircuitParameters p = cerebellum::load_circuit_config(o->config);
    refuse_output_over_input("--output", o->output, {o->input, o->config});
    const long ticks = cerebellum::replay_stream(p, o->input, o->output);
    fmt::print("replayed {} ticks of '{}' through a {}-joint, {}-channel circuit; wrote '{}'\n", ticks, o->input,
               p.joints, p.channels, o->output);
    return 0;
  };
}

}  // namespace mcnn::apps
