#include "mcnn/cerebellum/rff_rls_granular_layer.hpp"

#include "mcnn/cerebellum/granular_layer_registry.hpp"

#include "mcnn/io/field_json.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mcnn::cerebellum {

learning::RffRlsParameters rff_rls_parameters(const CircuitParameters& params) {
  const std::string offline =
      "is for offline learning (mcnn learn): the marginal-likelihood fit takes minutes inside one tick; a circuit's "
      "layer uses the median rule (docs/model.md §2.3)";
  const std::vector<RefusedGranularSetting> refused = {{"length_scale_rule", offline},
                                                       {"likelihood_iterations", offline},
                                                       {"likelihood_samples", offline},
                                                       {"n_in", "is the circuit's mossy-fibre count"},
                                                       {"n_out", "is the circuit's joint count"}};
  std::vector<std::string> allowed;  // every other field of the table
  for (const std::string_view name : io::field_names<learning::RffRlsParameters>()) {
    if (std::none_of(refused.begin(), refused.end(), [&](const auto& r) { return r.key == name; }))
      allowed.emplace_back(name);
  }
  const nlohmann::json settings = checked_granular_settings(params, allowed, refused);
  learning::RffRlsParameters p = learning::RffRlsParameters::defaults(params.inputs, params.joints);
  io::read_fields_json(settings, p, [](const std::string& key, const std::string& problem, const nlohmann::json& v) {
    throw std::invalid_argument(
        fmt::format("granular layer 'rff_rls': setting '{}' {} (got {})", key, problem, v.dump()));
  });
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
