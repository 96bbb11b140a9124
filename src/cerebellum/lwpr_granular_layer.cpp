#include "mcnn/cerebellum/lwpr_granular_layer.hpp"

#include <stdexcept>
#include <utility>

namespace mcnn::cerebellum {

GranularStatus LwprGranularLayer::step(const Eigen::Ref<const Eigen::VectorXd>& mf,
                                       const Eigen::Ref<const Eigen::VectorXd>& teach, bool learn,
                                       Eigen::Ref<Eigen::VectorXd> x_pf) noexcept {
  if (learn) {  // the update and the prediction of the updated model in one pass
    const learning::LwprStatus s = model_.update(mf, teach, x_pf);
    if (!learning::succeeded(s)) return GranularStatus::rejected;
    return s == learning::LwprStatus::capacity_grown ? GranularStatus::grew : GranularStatus::ok;
  }
  if (!learning::succeeded(model_.predict(mf, x_pf))) return GranularStatus::rejected;
  return GranularStatus::ok;
}

void LwprGranularLayer::load_bytes(const std::string& bytes, const std::string& where) {
  learning::Lwpr loaded = learning::Lwpr::from_binary(bytes, where);
  if (loaded.n_in() != model_.n_in() || loaded.n_out() != model_.n_out()) {
    throw std::runtime_error(where + ": granular LWPR has other dimensions than this circuit's");
  }
  model_ = std::move(loaded);
}

}  // namespace mcnn::cerebellum
