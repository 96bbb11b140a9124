#include "commands.hpp"

#include "mcnn/io/atomic_file.hpp"
#include "mcnn/learning/lwpr_benchmarks.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>

namespace mcnn::apps {

namespace {

struct CrossDemoOptions {
  std::string out = "out/cross";
  std::uint64_t seed = 1;
};

int run_cross_demo(const CrossDemoOptions& o) {
  std::filesystem::create_directories(o.out);
  learning::Lwpr model(learning::cross_benchmark_parameters());
  const learning::LwprBenchmarkResult r =
      learning::run_cross_benchmark(o.seed, learning::cross_benchmark_parameters(), &model);

  std::string surface = "x1,x2,truth,prediction,sigma\n";
  Eigen::VectorXd x(2), y(1), sigma(1);
  for (int a = 0; a < 81; ++a) {
    for (int b = 0; b < 81; ++b) {
      x << -1.0 + 0.025 * a, -1.0 + 0.025 * b;
      if (!learning::succeeded(model.predict_with_confidence(x, y, sigma))) throw std::runtime_error("predict failed");
      surface += fmt::format("{:.4f},{:.4f},{:.6f},{:.6f},{:.6f}\n", x[0], x[1], learning::cross_function(x[0], x[1]),
                             y[0], sigma[0]);
    }
  }
  io::write_file_atomically(o.out + "/cross_surface.csv", surface);

  std::string fields = "c1,c2,D11,D12,D22,trustworthy\n";
  for (int k = 0; k < model.num_receptive_fields(0); ++k) {
    const auto f = model.receptive_field(0, k);
    fields += fmt::format("{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{}\n", f.center[0], f.center[1], f.metric(0, 0),
                          f.metric(0, 1), f.metric(1, 1), f.trustworthy ? 1 : 0);
  }
  io::write_file_atomically(o.out + "/receptive_fields.csv", fields);
  fmt::print("cross function, seed {}: test MSE {:.5f} (nMSE {:.4f}) on the 41x41 grid, {} receptive fields\n", o.seed,
             r.test_mse, r.test_nmse, r.receptive_fields);
  fmt::print("wrote {0}/cross_surface.csv and {0}/receptive_fields.csv\n", o.out);
  return 0;
}

}  // namespace

std::function<int()> add_cross_demo_command(CLI::App& app) {
  auto o = std::make_shared<CrossDemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo-cross", "Train LWPR on the 2-D cross function; write the learned surface and receptive fields as CSV");
  cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the training data")->capture_default_str();
  return [o] { return run_cross_demo(*o); };
}

}  // namespace mcnn::apps
