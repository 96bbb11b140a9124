// Fuzzes the experiment-file reader (docs/model.md §6): YAML text → ExperimentConfig, with relative
// file names resolved against the shipped examples folder. Also builds the controller, the plant and
// the disturbance the file describes (what `mcnn run` does before the first tick).
#include "fuzz_input.hpp"

#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/io/yaml_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return mcnn::fuzz::refusing([&] {
    const YAML::Node root = mcnn::io::parse_config(mcnn::fuzz::text_of(data, size), "<fuzz>");
    const mcnn::experiments::ExperimentConfig x =
        mcnn::experiments::experiment_from_yaml(root, "<fuzz>", MCNN_SOURCE_DIR "/examples");
    if (x.joints > 64 || x.controller.inverse_circuit.lwpr.capacity > 4096) return;  // bounded work per input
    const mcnn::control::CerebellarController controller(x.controller, x.reference);
    (void)x.make_plant();
    (void)x.make_disturbance();
  });
}
