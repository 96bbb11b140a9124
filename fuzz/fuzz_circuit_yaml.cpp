// Fuzzes the circuit-configuration reader (cerebellum/circuit_config_yaml.hpp) and the LWPR settings
// reader (learning/lwpr_config_yaml.hpp): YAML text → parameters, validated.
#include "fuzz_input.hpp"

#include "mcnn/cerebellum/circuit_config_yaml.hpp"
#include "mcnn/io/yaml_reader.hpp"
#include "mcnn/learning/lwpr_config_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = mcnn::fuzz::text_of(data, size);
  mcnn::fuzz::refusing([&] {
    const YAML::Node root = mcnn::io::parse_config(text, "<fuzz>");
    (void)mcnn::cerebellum::circuit_parameters_from_yaml(root, "<fuzz>");
  });
  return mcnn::fuzz::refusing([&] {
    const YAML::Node root = mcnn::io::parse_config(text, "<fuzz>");
    mcnn::learning::LwprParameters p = mcnn::learning::LwprParameters::defaults(3, 2);
    mcnn::learning::apply_lwpr_yaml(root, p, "<fuzz>");
  });
}
