#include "mcnn/cerebellum/lwpr_granular_layer.hpp"

#include <stdexcept>
#include <utility>

namespace mcnn::cerebellum {

GranularStatus LwprGranularLayer::step(const Eigen::Ref<const Eigen::VectorXd>& mf,
                                       const Eigen::Ref<const Eigen::VectorXd>& teach, bool learn,
                                       Eigen::Ref<Eigen::VectorXd> x_pf) noexcept {
  bool grew = false;
  if (learn) {
    const learning::LwprStatus s = model_.update(mf, teach);
    if (!learning::succeeded(s)) return GranularStatus::rejected;
    grew = s == learning::LwprStatus::capacity_grown;
  }
  if (!learning::succeeded(model_.predict(mf, x_pf))) return GranularStatus::rejected;
  return grew ? GranularStatus::grew : GranularStatus::ok;
}

void LwprGranularLayer::load_bytes(const std::string& bytes, const std::string& where) {
  learning::Lwpr loaded = learning::Lwpr::from_binary(bytes, where);
  if (loaded.n_in() != model_.n_in() || loaded.n_out() != model_.n_out()) {
    throw std::runtime_error(where + ": granular LWPR has other dimensions than this circuit's");
  }
  model_ = std::move(loaded);
}

}  // namespace mcnn::cerebellum
