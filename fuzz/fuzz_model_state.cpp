// Fuzzes the loaders of saved models and states: LWPR models (binary and JSON,
// learning/lwpr.hpp from_binary), circuit states (Circuit::load_state_bytes) and controller states
// (CerebellarController::restore_state). The first byte picks the loader; the rest is the data. A
// refused input must leave the object as it was: checked by comparing its state before and after.
#include "fuzz_input.hpp"

#include "mcnn/cerebellum/circuit.hpp"
#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/control/planner.hpp"
#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/learning/lwpr.hpp"

#include <cstdlib>

namespace {

const mcnn::experiments::ExperimentConfig& arm2() {
  static const mcnn::experiments::ExperimentConfig x =
      mcnn::experiments::load_experiment(MCNN_SOURCE_DIR "/examples/arm2_IV.yaml");
  return x;
}

}  // namespace

/// Loads `bytes` into `object` with `load`; a refused state must leave it as `save` saw it before.
template <class Object, class Save, class Load>
int refused_leaves_unchanged(Object& object, Save save, Load load, const std::string& bytes) {
  const std::string before = save(object);
  try {
    load(object, bytes);
  } catch (const std::exception&) {
    if (save(object) != before) std::abort();  // a refused state changed the object
  }
  object.reset();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string bytes = mcnn::fuzz::text_of(data + 1, size - 1);
  switch (data[0] % 3) {
    case 0:
      return mcnn::fuzz::refusing([&] { (void)mcnn::learning::Lwpr::from_binary(bytes, "<fuzz>"); });
    case 1: {
      static mcnn::cerebellum::Circuit circuit(arm2().controller.inverse_circuit);
      return refused_leaves_unchanged(
          circuit, [](const auto& c) { return c.state_bytes(); },
          [](auto& c, const std::string& b) { c.load_state_bytes(b, "<fuzz>"); }, bytes);
    }
    default: {
      static mcnn::control::CerebellarController controller(arm2().controller, arm2().reference);
      return refused_leaves_unchanged(
          controller, [](const auto& c) { return c.save_state(); },
          [](auto& c, const std::string& b) { c.restore_state(b, "<fuzz>"); }, bytes);
    }
  }
}
