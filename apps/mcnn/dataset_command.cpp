#include "commands.hpp"
#include "shared_files.hpp"

#include "mcnn/experiments/inverse_dynamics_dataset.hpp"
#include "mcnn/io/seed.hpp"

#include <fmt/format.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace mcnn::apps {

namespace {

struct DatasetOptions {
  experiments::InverseDynamicsDatasetOptions id;
  std::string out, seed = "1";
};

int run_inverse_dynamics(DatasetOptions& o) {
  if (o.id.model_path.empty()) {
    o.id.model_path = find_model("arm7.xml");
    if (o.id.model_path.empty())
      throw std::runtime_error("the shipped model models/arm7.xml was not found; give --model");
  }
  const std::optional<std::uint64_t> seed = io::parse_seed(o.seed);
  if (!seed) throw std::invalid_argument(fmt::format("--seed: expected an integer 0 … 2^64 − 1 (got '{}')", o.seed));
  o.id.seed = *seed;
  const experiments::InverseDynamicsDataset data = experiments::make_inverse_dynamics_dataset(o.id);
  experiments::write_inverse_dynamics_dataset(data, o.id, o.out);
  const auto n = data.joints.size();
  fmt::print("wrote {}/train.dat ({} rows) and {}/test.dat ({} rows): {} inputs (q, q̇, q̈ of {}) and {} torques\n",
             o.out, data.train.rows(), o.out, data.test.rows(), 3 * n, fmt::join(data.joints, ", "), n);
  return 0;
}

}  // namespace

std::function<int()> add_dataset_command(CLI::App& app) {
  auto o = std::make_shared<DatasetOptions>();
  CLI::App* cmd = app.add_subcommand("dataset", "Make a data set for benchmarking the granular layers");
  cmd->require_subcommand(1);
  CLI::App* id = cmd->add_subcommand(
      "inverse-dynamics",
      "A SARCOS-like inverse-dynamics data set of a MuJoCo arm: sums of sinusoids per joint, torques from mj_inverse, "
      "seeded noise; rows q, q̇, q̈, τ");
  id->add_option("--out", o->out, "Folder for train.dat, test.dat and README.md")->required();
  id->add_option("--model", o->id.model_path, "MJCF model (default: the shipped 7-DOF arm, models/arm7.xml)");
  id->add_option("--seed", o->seed, "Seed of the trajectories and the noise (0 … 2^64 − 1)");
  id->add_option("--train-rows", o->id.train_rows, "Training rows (SARCOS: 44484)")->check(at_least(1));
  id->add_option("--test-rows", o->id.test_rows, "Test rows (SARCOS: 4449)")->check(at_least(0));
  id->add_option("--noise", o->id.noise, "Torque noise, as a fraction of each joint's torque standard deviation");
  id->add_option("--amplitude", o->id.amplitude,
                 "Sum of a joint's amplitudes, as a fraction of the room from its centre to the nearer limit");
  id->add_option("--sinusoids", o->id.sinusoids, "Sinusoids per joint")->check(at_least(1));
  id->add_option("--min-frequency", o->id.min_frequency, "Lowest sinusoid frequency, Hz");
  id->add_option("--max-frequency", o->id.max_frequency, "Highest sinusoid frequency, Hz");
  id->add_option("--segment", o->id.segment_seconds, "Seconds between new trajectory draws");
  id->add_option("--sample-period", o->id.sample_period, "Seconds between rows");
  return [o] { return run_inverse_dynamics(*o); };
}

}  // namespace mcnn::apps
