// A fifth plasticity rule, the worked example of docs/extending.md ("A new plasticity rule"):
// a homeostatic decay of a DCN weight towards zero, Δw = −rate · w · |d|^α, d = Nsym(x_dcn(k−1)).
// A rule is a struct with its name, the name of its weight, its parameters as a field table, and
// its delta(). To put it in every microcircuit, add it to PlasticityRules and apply it in
// microcircuit_step (include/mcnn/cerebellum/microcircuit.hpp); give it values in the presets
// (src/cerebellum/circuit_parameters.cpp). Files, state, CSV columns, YAML keys
// (plasticity.homeostasis.rate) and validation then follow from the list and the table.
// tests/extending/extending_test.cpp compiles it and checks it in a five-rule list.
#pragma once

#include <mcnn/io/field_table.hpp>

#include <cmath>
#include <string_view>
#include <tuple>

namespace example {

struct HomeostaticRule {
  static constexpr std::string_view name = "homeostasis";  // plasticity.homeostasis in files
  static constexpr std::string_view weight = "w_home";     // its weight in the state and CSV columns
  double rate = 1e-4;
  double alpha = 2.0;

  static constexpr auto fields() {
    using R = HomeostaticRule;
    return std::make_tuple(
        mcnn::io::field("rate", &R::rate, "decay rate", "1/tick", mcnn::io::non_negative),
        mcnn::io::field("alpha", &R::alpha, "exponent of the DCN activity", "", mcnn::io::non_negative));
  }

  /// Δw for the weight w and the normalised previous DCN output d.
  double delta(double w, double d) const { return -rate * w * std::pow(std::abs(d), alpha); }
};

}  // namespace example
