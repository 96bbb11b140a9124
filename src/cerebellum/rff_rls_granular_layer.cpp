#include "mcnn/cerebellum/rff_rls_granular_layer.hpp"

#include "mcnn/cerebellum/granular_layer_registry.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>
#include <utility>

namespace mcnn::cerebellum {

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& problem, const nlohmann::json& value) {
  throw std::invalid_argument(
      fmt::format("granular layer 'rff_rls': setting '{}' {} (got {})", key, problem, value.dump()));
}

int integer(const nlohmann::json& v, const std::string& key) {
  if (!v.is_number() || !std::isfinite(v.get<double>()) || std::floor(v.get<double>()) != v.get<double>() ||
      std::abs(v.get<double>()) > 2147483647.0)
    bad(key, "must be an integer", v);
  return static_cast<int>(v.get<double>());
}

double number(const nlohmann::json& v, const std::string& key) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) bad(key, "must be a finite number", v);
  return v.get<double>();
}

}  // namespace

learning::RffRlsParameters rff_rls_parameters(const CircuitParameters& params) {
  const std::string offline =
      "is for offline learning (mcnn learn): the marginal-likelihood fit takes minutes inside one tick; a circuit's "
      "layer uses the median rule (docs/model.md §2.3)";
  const nlohmann::json settings =
      checked_granular_settings(params,
                                {"features", "length_scale", "noise", "forgetting", "calibration", "median_factor",
                                 "seed", "solver", "calibration_predictor"},
                                {{"length_scale_rule", offline}, {"likelihood_iterations", offline}});
  learning::RffRlsParameters p = learning::RffRlsParameters::defaults(params.inputs, params.joints);
  for (const auto& [key, v] : settings.items()) {
    if (key == "features") p.features = integer(v, key);
    if (key == "calibration") p.calibration = integer(v, key);
    if (key == "seed") p.seed = integer(v, key);
    if (key == "noise") p.noise = number(v, key);
    if (key == "forgetting") p.forgetting = number(v, key);
    if (key == "median_factor") p.median_factor = number(v, key);
    if (key == "calibration_predictor") {
      if (!v.is_string() || !io::enum_from_name(v.get<std::string>(), p.calibration_predictor))
        bad(key, "must be " + io::enum_choices<learning::CalibrationPredictor>(), v);
    }
    if (key == "solver") {
      if (!v.is_string() || !io::enum_from_name(v.get<std::string>(), p.solver))
        bad(key, "must be " + io::enum_choices<learning::RlsSolver>(), v);
    }
    if (key == "length_scale") {
      if (v.is_array()) {
        if (static_cast<int>(v.size()) != params.inputs)
          bad(key, fmt::format("must have one entry per mossy-fibre input ({})", params.inputs), v);
        for (int d = 0; d < params.inputs; ++d) p.length_scale[d] = number(v[static_cast<std::size_t>(d)], key);
      } else {
        p.length_scale.setConstant(number(v, key));
      }
    }
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("granular layer 'rff_rls': {}", e.what()));
  }
  return p;
}

GranularStatus RffRlsGranularLayer::step(const Eigen::Ref<const Eigen::VectorXd>& mf,
                                         const Eigen::Ref<const Eigen::VectorXd>& teach, bool learn,
                                         Eigen::Ref<Eigen::VectorXd> x_pf) noexcept {
  if (learn && !learning::succeeded(model_.update(mf, teach))) return GranularStatus::rejected;
  if (!learning::succeeded(model_.predict(mf, x_pf))) return GranularStatus::rejected;
  return GranularStatus::ok;
}

void RffRlsGranularLayer::load_bytes(const std::string& bytes, const std::string& where) {
  learning::RffRls loaded = learning::RffRls::from_binary(bytes, where);
  const learning::RffRlsParameters& now = model_.parameters();
  if (loaded.n_in() != now.n_in || loaded.n_out() != now.n_out)
    throw std::runtime_error(where + ": granular rff_rls has other dimensions than this circuit's");
  model_ = std::move(loaded);
}

}  // namespace mcnn::cerebellum
