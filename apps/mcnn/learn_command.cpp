#include "commands.hpp"
#include "shared_files.hpp"

#include "mcnn/io/column_selection.hpp"
#include "mcnn/io/numeric_table.hpp"
#include "mcnn/learning/lwpr.hpp"
#include "mcnn/learning/lwpr_config_yaml.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcnn::apps {

namespace {

struct LearnOptions {
  std::string train, test, inputs, outputs, config, save;
  int epochs = 0;  // 0: from the config file (default 1)
  bool json = false;
};

/// Columns `cols` of `table`, one sample per column of the result (n_cols × rows).
Eigen::MatrixXd select(const io::NumericTable& table, const std::vector<int>& cols) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(cols.size()), table.data.rows());
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (cols[c] >= table.data.cols()) {
      throw std::invalid_argument(fmt::format("{}: column {} requested, but the file has {} columns", table.path,
                                              cols[c] + 1, table.data.cols()));
    }
    out.row(static_cast<Eigen::Index>(c)) = table.data.col(cols[c]).transpose();
  }
  return out;
}

/// Per-row variance of Y (samples in columns).
Eigen::VectorXd variance(const Eigen::MatrixXd& Y) {
  const Eigen::VectorXd mean = Y.rowwise().mean();
  return (Y.colwise() - mean).array().square().rowwise().mean();
}

void check(learning::LwprStatus s, std::int64_t row) {
  if (!learning::succeeded(s)) throw std::runtime_error(fmt::format("row {}: {}", row + 1, learning::describe(s)));
}

int run_learn(const LearnOptions& o) {
  using Clock = std::chrono::steady_clock;
  if (!o.save.empty()) refuse_output_over_input("--save", o.save, {o.train, o.test, o.config});
  const io::NumericTable train = io::read_numeric_table(o.train);
  const auto in_cols = io::parse_column_selection(o.inputs, static_cast<int>(train.data.cols()));
  const auto out_cols = io::parse_column_selection(o.outputs, static_cast<int>(train.data.cols()));
  for (const int c : out_cols) {  // a column the model is given cannot also be what it predicts
    if (std::find(in_cols.begin(), in_cols.end(), c) != in_cols.end())
      throw std::invalid_argument(
          fmt::format("--outputs '{}': column {} is also an input (--inputs '{}')", o.outputs, c + 1, o.inputs));
  }
  const Eigen::MatrixXd X = select(train, in_cols);
  const Eigen::MatrixXd Y = select(train, out_cols);
  const int n_in = static_cast<int>(X.rows()), n_out = static_cast<int>(Y.rows());

  learning::LwprConfigFile cfg;
  if (o.config.empty()) {
    cfg.params = learning::LwprParameters::defaults(n_in, n_out);
  } else {
    cfg = learning::load_lwpr_config_file(o.config, n_in, n_out);
  }
  if (o.epochs > 0) cfg.epochs = o.epochs;
  learning::Lwpr model(cfg.params);

  // Online pass(es): predict each row before learning from it.
  const Eigen::VectorXd var_train = variance(Y);
  Eigen::VectorXd yp(n_out);
  Eigen::VectorXd first_sse = Eigen::VectorXd::Zero(n_out), last_sse = first_sse, first_row_se = first_sse;
  double update_s = 0.0;
  std::int64_t updates = 0, growths = 0;
  for (int epoch = 0; epoch < cfg.epochs; ++epoch) {
    Eigen::VectorXd sse = Eigen::VectorXd::Zero(n_out);
    for (Eigen::Index i = 0; i < X.cols(); ++i) {
      check(model.predict(X.col(i), yp), i);
      sse += (yp - Y.col(i)).cwiseAbs2();
      if (epoch == 0 && i == 0) first_row_se = (yp - Y.col(i)).cwiseAbs2();
      const auto t0 = Clock::now();
      const learning::LwprStatus s = model.update(X.col(i), Y.col(i));
      update_s += std::chrono::duration<double>(Clock::now() - t0).count();
      check(s, i);
      growths += s == learning::LwprStatus::capacity_grown;
      ++updates;
    }
    if (epoch == 0) first_sse = sse;
    last_sse = sse;
  }
  const double rows = static_cast<double>(X.cols());
  const Eigen::VectorXd online_nmse = (first_sse / rows).cwiseQuotient(var_train);
  const Eigen::VectorXd last_nmse = (last_sse / rows).cwiseQuotient(var_train);
  // The first row is predicted by an empty model (0); this share of the online error is the same for any setting.
  const Eigen::VectorXd first_row_nmse = (first_row_se / rows).cwiseQuotient(var_train);

  nlohmann::json out;
  std::vector<double> test_nmse;
  double predict_us = 0.0;
  if (!o.test.empty()) {
    const io::NumericTable test = io::read_numeric_table(o.test);
    const Eigen::MatrixXd Xt = select(test, in_cols), Yt = select(test, out_cols);
    Eigen::VectorXd sse = Eigen::VectorXd::Zero(n_out);
    const auto t0 = Clock::now();
    for (Eigen::Index i = 0; i < Xt.cols(); ++i) {
      check(model.predict(Xt.col(i), yp), i);
      sse += (yp - Yt.col(i)).cwiseAbs2();
    }
    predict_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / static_cast<double>(Xt.cols());
    const Eigen::VectorXd nmse = (sse / static_cast<double>(Xt.cols())).cwiseQuotient(variance(Yt));
    test_nmse.assign(nmse.data(), nmse.data() + nmse.size());
    out["n_test"] = Xt.cols();
  }
  std::vector<int> rfs;
  for (int i = 0; i < n_out; ++i) rfs.push_back(model.num_receptive_fields(i));
  if (!o.save.empty()) model.save(o.save);  // checked against the inputs before training (below)

  const double update_us = updates > 0 ? 1e6 * update_s / static_cast<double>(updates) : 0.0;
  out["online_nmse"] = std::vector<double>(online_nmse.data(), online_nmse.data() + n_out);
  out["online_nmse_first_row_share"] = std::vector<double>(first_row_nmse.data(), first_row_nmse.data() + n_out);
  out["online_nmse_last_epoch"] = std::vector<double>(last_nmse.data(), last_nmse.data() + n_out);
  out["test_nmse"] = test_nmse;
  out["receptive_fields"] = rfs;
  out["update_us"] = update_us;
  out["predict_us"] = predict_us;
  out["epochs"] = cfg.epochs;
  out["n_train"] = X.cols();
  out["capacity_growths"] = growths;
  if (o.json) {
    fmt::print("{}\n", out.dump());
    return 0;
  }
  fmt::print("trained on {} rows x {} epoch(s) of '{}' ({} inputs, {} outputs)\n", X.cols(), cfg.epochs, o.train, n_in,
             n_out);
  fmt::print("online nMSE (first epoch, predict-then-update): {::.4f}\n",
             std::vector<double>(online_nmse.data(), online_nmse.data() + n_out));
  fmt::print("  of which the first row (empty model, predicts 0):  {::.4f}\n",
             std::vector<double>(first_row_nmse.data(), first_row_nmse.data() + n_out));
  if (cfg.epochs > 1) {
    fmt::print("online nMSE (last epoch):                       {::.4f}\n",
               std::vector<double>(last_nmse.data(), last_nmse.data() + n_out));
  }
  if (!test_nmse.empty()) fmt::print("test nMSE ('{}'): {::.4f}\n", o.test, test_nmse);
  fmt::print("receptive fields per output: {}\n", rfs);
  fmt::print("time: {:.3f} µs per update, {:.3f} µs per predict\n", update_us, predict_us);
  if (growths > 0)
    fmt::print("note: the receptive-field store grew {} time(s) beyond its capacity ({} per output)\n", growths,
               cfg.params.capacity);
  if (!o.save.empty()) fmt::print("model saved to '{}'\n", o.save);
  return 0;
}

}  // namespace

std::function<int()> add_learn_command(CLI::App& app) {
  auto o = std::make_shared<LearnOptions>();
  CLI::App* cmd = app.add_subcommand(
      "learn", "Learn a mapping online with LWPR from a numeric text file (predict, then update, row by row)");
  cmd->add_option("--train", o->train, "Training file: whitespace- or comma-separated numbers, one sample per row")
      ->required();
  cmd->add_option("--test", o->test, "Test file, same columns");
  cmd->add_option("--inputs", o->inputs, "Input columns, 1-based: '1-12' or '1,3,5-7'")->required();
  cmd->add_option("--outputs", o->outputs, "Output columns, 1-based")->required();
  cmd->add_option("--config", o->config, "YAML file of LWPR parameters (reference-library names) and 'epochs'");
  cmd->add_option("--epochs", o->epochs, "Passes over the training file (overrides the config)")->check(at_least(1));
  cmd->add_option("--save", o->save, "Save the trained model (JSON if the name ends in .json, else binary)");
  cmd->add_flag("--json", o->json, "Print the results as one JSON object");
  return [o] { return run_learn(*o); };
}

}  // namespace mcnn::apps
