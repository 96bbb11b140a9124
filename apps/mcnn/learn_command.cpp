#include "commands.hpp"
#include "shared_files.hpp"

#include "mcnn/io/column_selection.hpp"
#include "mcnn/io/field_table.hpp"
#include "mcnn/io/numeric_table.hpp"
#include "mcnn/learning/lwpr.hpp"
#include "mcnn/learning/lwpr_config_yaml.hpp"
#include "mcnn/learning/rff_rls.hpp"
#include "mcnn/learning/rff_rls_config_yaml.hpp"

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
  std::string train, test, inputs, outputs, config, save, model = "lwpr";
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

/// The columns the model reads and predicts, checked against each other.
struct LearnData {
  std::vector<int> in_cols, out_cols;
  std::vector<std::string> columns;  ///< the training file's header (empty without one)
  Eigen::MatrixXd X, Y;
};

LearnData read_training(const LearnOptions& o) {
  const io::NumericTable train = io::read_numeric_table(o.train);
  LearnData d;
  d.columns = train.columns;
  d.in_cols = io::parse_column_selection(o.inputs, static_cast<int>(train.data.cols()), train.columns);
  d.out_cols = io::parse_column_selection(o.outputs, static_cast<int>(train.data.cols()), train.columns);
  for (const int c : d.out_cols) {  // a column the model is given cannot also be what it predicts
    if (std::find(d.in_cols.begin(), d.in_cols.end(), c) != d.in_cols.end())
      throw std::invalid_argument(
          fmt::format("--outputs '{}': column {} is also an input (--inputs '{}')", o.outputs, c + 1, o.inputs));
  }
  d.X = select(train, d.in_cols);
  d.Y = select(train, d.out_cols);
  return d;
}

std::vector<double> as_list(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

/// Online pass(es) over the training rows (predict each row, then learn it), then the test file:
/// the figures every model reports. `growths` counts updates that returned capacity_grown.
template <class Model>
nlohmann::json train_and_test(Model& model, int epochs, const LearnOptions& o, const LearnData& d,
                              std::int64_t& growths) {
  using Clock = std::chrono::steady_clock;
  const Eigen::MatrixXd& X = d.X;
  const Eigen::MatrixXd& Y = d.Y;
  const auto n_out = Y.rows();
  const Eigen::VectorXd var_train = variance(Y);
  Eigen::VectorXd yp(n_out);
  Eigen::VectorXd first_sse = Eigen::VectorXd::Zero(n_out), last_sse = first_sse, first_row_se = first_sse;
  double update_s = 0.0;
  std::int64_t updates = 0;
  for (int epoch = 0; epoch < epochs; ++epoch) {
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
  nlohmann::json out;
  out["online_nmse"] = as_list((first_sse / rows).cwiseQuotient(var_train));
  // The first row is predicted by an empty model; this share of the online error is the same for any setting.
  out["online_nmse_first_row_share"] = as_list((first_row_se / rows).cwiseQuotient(var_train));
  out["online_nmse_last_epoch"] = as_list((last_sse / rows).cwiseQuotient(var_train));
  std::vector<double> test_nmse;
  double predict_us = 0.0;
  if (!o.test.empty()) {
    const io::NumericTable test = io::read_numeric_table(o.test);
    if (!test.columns.empty() && !d.columns.empty() && test.columns != d.columns)
      throw std::invalid_argument(fmt::format("{}: its header differs from the training file's ({})", o.test, o.train));
    const Eigen::MatrixXd Xt = select(test, d.in_cols), Yt = select(test, d.out_cols);
    Eigen::VectorXd sse = Eigen::VectorXd::Zero(n_out);
    const auto t0 = Clock::now();
    for (Eigen::Index i = 0; i < Xt.cols(); ++i) {
      check(model.predict(Xt.col(i), yp), i);
      sse += (yp - Yt.col(i)).cwiseAbs2();
    }
    predict_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / static_cast<double>(Xt.cols());
    test_nmse = as_list((sse / static_cast<double>(Xt.cols())).cwiseQuotient(variance(Yt)));
    out["n_test"] = Xt.cols();
  }
  out["test_nmse"] = test_nmse;
  out["update_us"] = updates > 0 ? 1e6 * update_s / static_cast<double>(updates) : 0.0;
  out["predict_us"] = predict_us;
  out["epochs"] = epochs;
  out["n_train"] = X.cols();
  return out;
}

int print_results(const nlohmann::json& out, const LearnOptions& o, const std::string& model_line) {
  if (o.json) {
    fmt::print("{}\n", out.dump());
    return 0;
  }
  const auto list = [&](const char* key) { return out[key].get<std::vector<double>>(); };
  fmt::print("trained {} on {} rows x {} epoch(s) of '{}' ({} inputs, {} outputs)\n", out["model"].get<std::string>(),
             out["n_train"].get<std::int64_t>(), out["epochs"].get<int>(), o.train, out["n_in"].get<int>(),
             out["n_out"].get<int>());
  fmt::print("online nMSE (first epoch, predict-then-update): {::.4f}\n", list("online_nmse"));
  fmt::print("  of which the first row (empty model):          {::.4f}\n", list("online_nmse_first_row_share"));
  if (out["epochs"].get<int>() > 1)
    fmt::print("online nMSE (last epoch):                       {::.4f}\n", list("online_nmse_last_epoch"));
  if (!out["test_nmse"].empty()) fmt::print("test nMSE ('{}'): {::.4f}\n", o.test, list("test_nmse"));
  fmt::print("{}\n", model_line);
  fmt::print("time: {:.3f} µs per update, {:.3f} µs per predict\n", out["update_us"].get<double>(),
             out["predict_us"].get<double>());
  if (!o.save.empty()) fmt::print("model saved to '{}'\n", o.save);
  return 0;
}

int run_lwpr(const LearnOptions& o, const LearnData& d) {
  const int n_in = static_cast<int>(d.X.rows()), n_out = static_cast<int>(d.Y.rows());
  learning::LwprConfigFile cfg;
  if (o.config.empty()) {
    cfg.params = learning::LwprParameters::defaults(n_in, n_out);
  } else {
    cfg = learning::load_lwpr_config_file(o.config, n_in, n_out);
  }
  if (o.epochs > 0) cfg.epochs = o.epochs;
  learning::Lwpr model(cfg.params);
  std::int64_t growths = 0;
  nlohmann::json out = train_and_test(model, cfg.epochs, o, d, growths);
  std::vector<int> rfs;
  for (int i = 0; i < n_out; ++i) rfs.push_back(model.num_receptive_fields(i));
  if (!o.save.empty()) model.save(o.save);  // checked against the inputs before training
  out["model"] = "lwpr";
  out["n_in"] = n_in;
  out["n_out"] = n_out;
  out["receptive_fields"] = rfs;
  out["capacity_growths"] = growths;
  std::string line = fmt::format("receptive fields per output: {}", rfs);
  if (growths > 0)
    line += fmt::format("\nnote: the receptive-field store grew {} time(s) beyond its capacity ({} per output)",
                        growths, cfg.params.capacity);
  return print_results(out, o, line);
}

int run_rff_rls(const LearnOptions& o, const LearnData& d) {
  const int n_in = static_cast<int>(d.X.rows()), n_out = static_cast<int>(d.Y.rows());
  learning::RffRlsConfigFile cfg;
  if (o.config.empty()) {
    cfg.params = learning::RffRlsParameters::defaults(n_in, n_out);
  } else {
    cfg = learning::load_rff_rls_config_file(o.config, n_in, n_out);
  }
  if (o.epochs > 0) cfg.epochs = o.epochs;
  if (!o.save.empty() && o.save.size() >= 5 && o.save.compare(o.save.size() - 5, 5, ".json") == 0)
    throw std::invalid_argument(fmt::format("--save '{}': rff_rls models are saved in the binary format only", o.save));
  if (cfg.params.calibration >= d.X.cols())
    throw std::invalid_argument(fmt::format(
        "calibration: {} samples asked, but '{}' has {} rows; the model learns from the rows after them (set "
        "calibration lower in --config)",
        cfg.params.calibration, o.train, d.X.cols()));
  learning::RffRls model(cfg.params);
  std::int64_t growths = 0;
  nlohmann::json out = train_and_test(model, cfg.epochs, o, d, growths);
  if (!o.save.empty()) model.save(o.save);
  out["model"] = "rff_rls";
  out["n_in"] = n_in;
  out["n_out"] = n_out;
  out["features"] = cfg.params.features;
  out["length_scale"] = as_list(model.length_scale());
  const learning::LengthScaleRule applied = model.length_scale_rule_applied();
  out["length_scale_rule"] = std::string(io::enum_name(applied));  // the rule applied, not only the one asked for
  out["model_bytes"] = model.allocated_bytes();
  const std::string rule =
      applied == cfg.params.length_scale_rule
          ? std::string(io::enum_name(applied))
          : "median (the marginal-likelihood fit ran out of memory for its calibration x calibration matrices)";
  return print_results(
      out, o,
      fmt::format("{} random features; length scales ({} rule) {::.4g}; {:.1f} MB of state", cfg.params.features, rule,
                  as_list(model.length_scale()), static_cast<double>(model.allocated_bytes()) / 1e6));
}

int run_learn(const LearnOptions& o) {
  if (!o.save.empty()) refuse_output_over_input("--save", o.save, {o.train, o.test, o.config});
  const LearnData d = read_training(o);
  if (o.model == "rff_rls") return run_rff_rls(o, d);
  return run_lwpr(o, d);
}

}  // namespace

std::function<int()> add_learn_command(CLI::App& app) {
  auto o = std::make_shared<LearnOptions>();
  CLI::App* cmd = app.add_subcommand("learn",
                                     "Learn a mapping online (LWPR or random-feature RLS) from a numeric text file "
                                     "(predict, then update, row by row)");
  cmd->add_option("--train", o->train, "Training file: whitespace- or comma-separated numbers, one sample per row")
      ->required();
  cmd->add_option("--test", o->test, "Test file, same columns");
  cmd->add_option("--inputs", o->inputs,
                  "Input columns, 1-based: '1-12' or '1,3,5-7', or names of the file's header row: 'x1,x2'")
      ->required();
  cmd->add_option("--outputs", o->outputs, "Output columns, 1-based or by name")->required();
  cmd->add_option("--model", o->model, "The regressor: lwpr (default) or rff_rls (random Fourier features + RLS)")
      ->check(CLI::IsMember({"lwpr", "rff_rls"}));
  cmd->add_option("--config", o->config,
                  "YAML file of the model's parameters (LWPR: reference-library names; rff_rls: features, "
                  "length_scale, noise, forgetting, calibration, median_factor, seed, solver, length_scale_rule, "
                  "likelihood_iterations, calibration_predictor) and 'epochs'");
  cmd->add_option("--epochs", o->epochs, "Passes over the training file (overrides the config)")->check(at_least(1));
  cmd->add_option("--save", o->save, "Save the trained model (JSON if the name ends in .json, else binary)");
  cmd->add_flag("--json", o->json, "Print the results as one JSON object");
  return [o] { return run_learn(*o); };
}

}  // namespace mcnn::apps
