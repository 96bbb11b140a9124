// mcnn.cerebellum: CircuitParameters, Circuit (signals and weights as read-only numpy views of its
// state) and Network.
#include "bindings.hpp"
#include "field_properties.hpp"

#include "mcnn/cerebellum/circuit.hpp"
#include "mcnn/cerebellum/circuit_config_yaml.hpp"
#include "mcnn/cerebellum/circuit_serialization.hpp"
#include "mcnn/cerebellum/network.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <type_traits>

namespace mcnn::python {

namespace {

using cerebellum::Circuit;
using cerebellum::CircuitParameters;
using cerebellum::CircuitState;
using cerebellum::Network;
using cerebellum::PlasticityRules;

/// A circuit configuration from a dict or YAML file with the keys of a circuit file.
CircuitParameters circuit_parameters_from(py::handle source) {
  if (py::isinstance<CircuitParameters>(source)) return source.cast<CircuitParameters>();
  const ConfigSource c = config_source(source, "a circuit configuration");
  return cerebellum::circuit_parameters_from_yaml(c.root, c.where);
}

/// Calls f(field) for the field `field_name` of rule `rule_name` (ValueError naming the choices otherwise).
template <class F>
void with_rule_field(const std::string& rule_name, const std::string& field_name, F&& f) {
  bool found_rule = false, found = false;
  std::string rules, fields;
  PlasticityRules::for_each([&]<class R>(std::type_identity<R>, std::size_t) {
    rules += (rules.empty() ? "" : ", ") + std::string(R::name);
    if (R::name != rule_name) return;
    found_rule = true;
    io::for_each_field(R::fields(), [&](const auto& field) {
      fields += (fields.empty() ? "" : ", ") + std::string(field.name);
      if (field.name == field_name) found = true, f(std::type_identity<R>{}, field);
    });
  });
  if (!found_rule) throw py::value_error(fmt::format("no plasticity rule '{}' (rules: {})", rule_name, rules));
  if (!found) throw py::value_error(fmt::format("rule {} has no parameter '{}' ({})", rule_name, field_name, fields));
}

Eigen::MatrixXd get_plasticity(const CircuitParameters& p, const std::string& rule, const std::string& name) {
  Eigen::MatrixXd out(p.joints, p.channels);
  with_rule_field(rule, name, [&]<class R>(std::type_identity<R>, const auto& field) {
    for (int n = 0; n < p.joints; ++n)
      for (int c = 0; c < p.channels; ++c) out(n, c) = field.of(p.at(n, c).template rule<R>());
  });
  return out;
}

/// A number (every joint and channel) or an N × C array.
Eigen::MatrixXd per_channel(py::handle v, const CircuitParameters& p, const std::string& name, const io::Bounds& b) {
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v))
    return Eigen::MatrixXd::Constant(p.joints, p.channels, number_arg(v, name, b));
  const auto a = matrix_arg(v, p.joints, p.channels, name.c_str());
  Eigen::MatrixXd m = Eigen::Map<const Eigen::MatrixXd>(a.data(), p.joints, p.channels);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (!b.contains(m.data()[i]))
      throw py::value_error(fmt::format("{}: entries must be {} (got {})", name, b.describe(), m.data()[i]));
  }
  return m;
}

void set_plasticity(CircuitParameters& p, const std::string& rule, const std::string& name, py::handle v) {
  with_rule_field(rule, name, [&]<class R>(std::type_identity<R>, const auto& field) {
    using T = typename std::decay_t<decltype(field)>::value_type;  // double, or int (a lag in ticks)
    const Eigen::MatrixXd m = per_channel(v, p, rule + "." + name, field.bounds);
    if constexpr (std::is_same_v<T, int>) {
      for (Eigen::Index i = 0; i < m.size(); ++i) {
        if (m.data()[i] != std::floor(m.data()[i]))
          throw py::value_error(fmt::format("{}.{}: entries must be integers (got {})", rule, name, m.data()[i]));
      }
    }
    for (int n = 0; n < p.joints; ++n)
      for (int c = 0; c < p.channels; ++c) field.of(p.at(n, c).template rule<R>()) = static_cast<T>(m(n, c));
  });
}

/// range_io as an N × C × 2 array.
py::array_t<double> get_range_io(const CircuitParameters& p) {
  py::array_t<double> a({p.joints, p.channels, 2});
  auto r = a.mutable_unchecked<3>();
  for (int n = 0; n < p.joints; ++n)
    for (int c = 0; c < p.channels; ++c) r(n, c, 0) = p.at(n, c).range_io.lo, r(n, c, 1) = p.at(n, c).range_io.hi;
  return a;
}
void set_range_io(CircuitParameters& p, py::handle v) {
  const auto a = as_doubles(v, "range_io");
  const bool one = a.ndim() == 1 && a.shape(0) == 2;
  if (!one && !(a.ndim() == 3 && a.shape(0) == p.joints && a.shape(1) == p.channels && a.shape(2) == 2))
    throw py::value_error(fmt::format("range_io must be [lo, hi] or have shape ({}, {}, 2)", p.joints, p.channels));
  for (int n = 0; n < p.joints; ++n)
    for (int c = 0; c < p.channels; ++c) {
      const double* lohi = one ? a.data() : a.data() + (n * p.channels + c) * 2;
      if (!(std::isfinite(lohi[0]) && std::isfinite(lohi[1]) && lohi[0] < lohi[1]))
        throw py::value_error(
            fmt::format("range_io[{}][{}] must be finite with lo < hi (got [{}, {}])", n, c, lohi[0], lohi[1]));
    }
  for (int n = 0; n < p.joints; ++n)
    for (int c = 0; c < p.channels; ++c) {
      const double* lohi = one ? a.data() : a.data() + (n * p.channels + c) * 2;
      p.at(n, c).range_io = {lohi[0], lohi[1]};
    }
}

/// The per-joint fields of JointParameters as properties of CircuitParameters: a number field is an
/// (N,) array (a number sets every joint), a range an (N, 2) array (one [lo, hi] sets every joint).
void def_joint_fields(py::class_<CircuitParameters>& cls) {
  io::for_each_field(cerebellum::JointParameters::fields(), [&](const auto& f) {
    using T = typename std::decay_t<decltype(f)>::value_type;
    const std::string name(f.name), doc = field_doc(f) + "; one entry per joint";
    if constexpr (std::is_same_v<T, double>) {
      cls.def_property(
          name.c_str(),
          [f](const CircuitParameters& p) {
            Eigen::VectorXd v(p.joints);
            for (int n = 0; n < p.joints; ++n) v[n] = f.of(p.joint[static_cast<std::size_t>(n)]);
            return v;
          },
          [f](CircuitParameters& p, py::handle v) {
            const Eigen::VectorXd x = vector_value(v, p.joints, f.name, f.bounds);
            for (int n = 0; n < p.joints; ++n) f.of(p.joint[static_cast<std::size_t>(n)]) = x[n];
          },
          doc.c_str());
    } else if constexpr (std::is_same_v<T, bool>) {
      cls.def_property(
          name.c_str(),
          [f](const CircuitParameters& p) {
            py::array_t<bool> v(p.joints);
            auto out = v.mutable_unchecked<1>();
            for (int n = 0; n < p.joints; ++n) out(n) = f.of(p.joint[static_cast<std::size_t>(n)]);
            return v;
          },
          [f](CircuitParameters& p, py::handle v) {
            if (py::isinstance<py::bool_>(v)) {
              for (int n = 0; n < p.joints; ++n) f.of(p.joint[static_cast<std::size_t>(n)]) = v.cast<bool>();
              return;
            }
            const py::array a = py::array::ensure(v);
            if (!a || a.ndim() != 1 || a.shape(0) != p.joints || a.dtype().kind() != 'b')
              throw py::value_error(fmt::format("{} must be a bool or {} bools", f.name, p.joints));
            const auto b = a.cast<py::array_t<bool>>().unchecked<1>();
            for (int n = 0; n < p.joints; ++n) f.of(p.joint[static_cast<std::size_t>(n)]) = b(n);
          },
          doc.c_str());
    } else if constexpr (std::is_same_v<T, cerebellum::SignalRange>) {
      cls.def_property(
          name.c_str(),
          [f](const CircuitParameters& p) {
            Eigen::MatrixXd v(p.joints, 2);
            for (int n = 0; n < p.joints; ++n) {
              const auto& r = f.of(p.joint[static_cast<std::size_t>(n)]);
              v(n, 0) = r.lo, v(n, 1) = r.hi;
            }
            return v;
          },
          [f](CircuitParameters& p, py::handle v) {
            const auto a = as_doubles(v, std::string(f.name).c_str());
            const bool one = a.ndim() == 1 && a.shape(0) == 2;
            if (!one && !(a.ndim() == 2 && a.shape(0) == p.joints && a.shape(1) == 2))
              throw py::value_error(fmt::format("{} must be [lo, hi] or have shape ({}, 2)", f.name, p.joints));
            for (int n = 0; n < p.joints; ++n) {
              const double* lohi = one ? a.data() : a.data() + 2 * n;
              if (!(std::isfinite(lohi[0]) && std::isfinite(lohi[1]) && lohi[0] < lohi[1]))
                throw py::value_error(fmt::format("{}[{}] must be finite with lo < hi", f.name, n));
            }
            for (int n = 0; n < p.joints; ++n) {
              const double* lohi = one ? a.data() : a.data() + 2 * n;
              f.of(p.joint[static_cast<std::size_t>(n)]) = {lohi[0], lohi[1]};
            }
          },
          doc.c_str());
    }
  });
}

/// Everything a CircuitParameters holds, by attribute name (for pickling and to_dict).
py::dict parameters_state(const CircuitParameters& p) {
  py::object self = py::cast(p);
  py::dict d;
  for (const char* k : {"joints", "channels", "inputs"}) d[k] = self.attr(k);
  for (auto name : self.attr("_state_attributes")) d[name] = self.attr(name);
  py::dict plasticity;
  PlasticityRules::for_each([&]<class R>(std::type_identity<R>, std::size_t) {
    py::dict rule;
    io::for_each_field(R::fields(), [&](const auto& f) {
      rule[py::str(std::string(f.name))] = get_plasticity(p, std::string(R::name), std::string(f.name));
    });
    plasticity[py::str(std::string(R::name))] = rule;
  });
  d["plasticity"] = plasticity;
  return d;
}
CircuitParameters parameters_from_state(const py::dict& d) {
  CircuitParameters p =
      CircuitParameters::make(d["joints"].cast<int>(), d["channels"].cast<int>(), d["inputs"].cast<int>());
  py::object self = py::cast(p);
  for (auto kv : d) {
    const std::string k = kv.first.cast<std::string>();
    if (k == "plasticity") {
      for (auto rule : kv.second.cast<py::dict>())
        for (auto f : rule.second.cast<py::dict>())
          set_plasticity(self.cast<CircuitParameters&>(), rule.first.cast<std::string>(), f.first.cast<std::string>(),
                         f.second);
    } else if (k != "joints" && k != "channels" && k != "inputs") {
      self.attr(kv.first) = kv.second;
    }
  }
  return self.cast<CircuitParameters>();
}

py::array_t<double> tick(Circuit& c, py::handle mf, py::handle teach, py::handle errors, py::handle x_pf) {
  const CircuitParameters& p = c.parameters();
  const auto mfa = vector_arg(mf, p.inputs, "mf");
  const auto ta = vector_arg(teach, p.joints, "teach");
  const auto ea = matrix_arg(errors, p.joints, p.channels, "errors");
  py::array_t<double> out(p.joints);
  Eigen::Map<Eigen::VectorXd> om(out.mutable_data(), p.joints);
  const Eigen::Map<const Eigen::MatrixXd> em(ea.data(), p.joints, p.channels);
  cerebellum::CircuitStatus s;
  if (x_pf.is_none()) {
    s = c.tick(map_vector(mfa), map_vector(ta), em, om);
  } else {
    const auto xa = vector_arg(x_pf, p.joints, "x_pf");
    s = c.tick(map_vector(mfa), map_vector(ta), em, map_vector(xa), om);
  }
  if (!cerebellum::succeeded(s)) throw py::value_error(fmt::format("Circuit.tick: {}", cerebellum::describe(s)));
  return out;
}

/// The signals of CircuitState::signal_fields() and the weights of PlasticityRules as read-only views.
template <class Class, class GetState>
void def_state_views(Class& cls, GetState state_of) {
  py::list names;
  io::for_each_field(CircuitState::signal_fields(), [&](const auto& s) {
    const std::string name(s.name), doc = std::string(s.doc) + " (read-only view of the last tick)";
    names.append(name);
    cls.def_property_readonly(
        name.c_str(), [s, state_of](py::object self) { return view(state_of(self).*(s.member), self); }, doc.c_str());
  });
  PlasticityRules::for_each([&]<class R>(std::type_identity<R>, std::size_t) {
    const std::string name(R::weight), doc = fmt::format("weights of the {} synapses, N × C (read-only view)", R::name);
    names.append(name);
    cls.def_property_readonly(
        name.c_str(), [state_of](py::object self) { return view(state_of(self).template weight<R>(), self); },
        doc.c_str());
  });
  cls.attr("_signals") = py::tuple(names);
}

}  // namespace

void bind_cerebellum(py::module_& root) {
  py::module_ m = root.def_submodule(
      "cerebellum",
      "Modular cerebellar circuits: granular layer, Purkinje cells, DCN, four plasticity rules (docs/model.md §3).");

  py::class_<CircuitParameters> params(m, "CircuitParameters", R"doc(
Configuration of one circuit: N joints, C channels per joint, D mossy-fibre inputs, the granular layer
and the plasticity of every microcircuit (docs/model.md §3). Attributes are named as in circuit files.

CircuitParameters(joints, channels, inputs): the Appendix-B plasticity, ranges [-1, 1], gain 1 and the
authors' granular LWPR. CircuitParameters(config): a dict or YAML file with the keys of a circuit file
(joints, channels, inputs, lwpr, range_io, output_gain, preset, plasticity, ...).)doc");
  params.def(py::init(&CircuitParameters::make), py::arg("joints"), py::arg("channels"), py::arg("inputs"))
      .def(py::init(&circuit_parameters_from), py::arg("config"))
      .def_readwrite("lwpr", &CircuitParameters::lwpr, "the granular LWPR's settings (n_in = D, n_out = N)")
      .def_readwrite("granular", &CircuitParameters::granular,
                     "the granular layer: 'lwpr', 'external' (x_pf given to every tick) or a registered name")
      .def_readwrite("granular_settings", &CircuitParameters::granular_settings,
                     "settings of a registered granular layer other than LWPR, as JSON text")
      .def_property(
          "clip",
          [](const CircuitParameters& p) -> std::optional<std::pair<double, double>> {
            if (!p.clip_weights) return std::nullopt;
            return std::pair{p.weight_min, p.weight_max};
          },
          [](CircuitParameters& p, std::optional<std::pair<double, double>> c) {
            if (c && !(std::isfinite(c->first) && std::isfinite(c->second) && c->first < c->second))
              throw py::value_error(
                  fmt::format("clip must be (lo, hi) with lo < hi (got ({}, {}))", c->first, c->second));
            p.clip_weights = c.has_value();
            p.weight_min = c ? c->first : -std::numeric_limits<double>::infinity();
            p.weight_max = c ? c->second : std::numeric_limits<double>::infinity();
          },
          "None, or (lo, hi): every weight is clipped to [lo, hi] after each change")
      .def_property("range_io", &get_range_io, &set_range_io,
                    "error range per joint and channel, N × C × 2 ([lo, hi] sets all): e[n][c] → io = Nsym(e; range)")
      .def("get_plasticity", &get_plasticity, py::arg("rule"), py::arg("parameter"),
           "The N × C values of a plasticity parameter, e.g. get_plasticity('io_dcn', 'mtp') (also "
           "p.plasticity.io_dcn.mtp).")
      .def("set_plasticity", &set_plasticity, py::arg("rule"), py::arg("parameter"), py::arg("value"),
           "Sets a plasticity parameter: a number for every microcircuit, or an N × C array.")
      .def_static(
          "rules",
          [] {
            py::dict d;
            PlasticityRules::for_each([&]<class R>(std::type_identity<R>, std::size_t) {
              py::list fields;
              io::for_each_field(R::fields(), [&](const auto& f) { fields.append(std::string(f.name)); });
              d[py::str(std::string(R::name))] = py::tuple(fields);
            });
            return d;
          },
          "The plasticity rules and their parameters, in the order of the tick: {rule: (parameter, ...)}.")
      .def(
          "apply_preset",
          [](CircuitParameters& p, const std::string& name) {
            cerebellum::PlasticityPreset preset{};
            if (!io::enum_from_name(name, preset))
              throw py::value_error(
                  fmt::format("preset must be {} (got '{}')", io::enum_choices<cerebellum::PlasticityPreset>(), name));
            p.apply_preset(preset);
          },
          py::arg("preset"), "Sets every microcircuit's plasticity from a preset (appendix_b, table_c1_forward, ...).")
      .def("validate", &CircuitParameters::validate, "Raises ValueError naming the first inconsistency.")
      .def("to_json", &cerebellum::circuit_parameters_json, "Every setting, fully resolved, as canonical JSON text.")
      .def("to_dict", &parameters_state, "Every setting as a dict of attribute values (what pickling stores).")
      .def(py::pickle(&parameters_state, &parameters_from_state))
      .def("__copy__", [](const CircuitParameters& p) { return p; })
      .def("__deepcopy__", [](const CircuitParameters& p, py::dict) { return p; });
  def_fields<CircuitParameters>(params, {"joints", "channels", "inputs"});
  def_joint_fields(params);
  {
    py::list state;
    for (auto name : params.attr("_fields"))
      if (name.cast<std::string>() != "joints" && name.cast<std::string>() != "channels" &&
          name.cast<std::string>() != "inputs")
        state.append(name);
    for (const char* k : {"lwpr", "granular", "granular_settings", "clip", "range_io"}) state.append(k);
    io::for_each_field(cerebellum::JointParameters::fields(),
                       [&](const auto& f) { state.append(std::string(f.name)); });
    params.attr("_state_attributes") = py::tuple(state);
  }

  py::class_<Circuit> circuit(m, "Circuit", R"doc(
One Modular Cerebellar Circuit (docs/model.md §3): Circuit(parameters) or Circuit(config dict / YAML file).

tick(mf, teach, errors, x_pf=None) -> output: mossy fibres (D,), teaching signal (N,), errors (N, C);
x_pf (N,) only for granular 'external'. Every signal of the last tick and every weight is a read-only
numpy view of the C++ state (no copy): circuit.x_dcn, circuit.w_iodcn, ... (see _signals).)doc");
  circuit.def(py::init([](py::handle config) { return Circuit(circuit_parameters_from(config)); }), py::arg("config"))
      .def("tick", &tick, py::arg("mf"), py::arg("teach"), py::arg("errors"), py::arg("x_pf") = py::none(),
           "One tick; returns output_gain ⊙ x_dcn (N,). ValueError for wrong shapes or NaN (state unchanged).")
      .def(
          "tick_many",
          [](Circuit& c, py::handle MF, py::handle TEACH, py::handle ERRORS) {
            const CircuitParameters& p = c.parameters();
            const auto mf = as_doubles(MF, "mf");
            const auto teach = as_doubles(TEACH, "teach");
            const auto errors = as_doubles(ERRORS, "errors");
            if (mf.ndim() != 2 || mf.shape(1) != p.inputs || teach.ndim() != 2 || teach.shape(1) != p.joints ||
                errors.ndim() != 3 || errors.shape(1) != p.joints || errors.shape(2) != p.channels ||
                teach.shape(0) != mf.shape(0) || errors.shape(0) != mf.shape(0))
              throw py::value_error(fmt::format("tick_many needs mf (T, {}), teach (T, {}) and errors (T, {}, {})",
                                                p.inputs, p.joints, p.joints, p.channels));
            const py::ssize_t T = mf.shape(0);
            py::array_t<double> out({T, static_cast<py::ssize_t>(p.joints)});
            Eigen::MatrixXd e(p.joints, p.channels);
            cerebellum::CircuitStatus bad = cerebellum::CircuitStatus::ok;
            py::ssize_t bad_row = -1;
            {
              py::gil_scoped_release release;
              for (py::ssize_t k = 0; k < T && bad_row < 0; ++k) {
                for (int n = 0; n < p.joints; ++n)
                  for (int ch = 0; ch < p.channels; ++ch)
                    e(n, ch) = errors.data()[(k * p.joints + n) * p.channels + ch];
                Eigen::Map<Eigen::VectorXd> o(out.mutable_data() + k * p.joints, p.joints);
                const auto s = c.tick(Eigen::Map<const Eigen::VectorXd>(mf.data() + k * p.inputs, p.inputs),
                                      Eigen::Map<const Eigen::VectorXd>(teach.data() + k * p.joints, p.joints), e, o);
                if (!cerebellum::succeeded(s)) bad = s, bad_row = k;
              }
            }
            if (bad_row >= 0)
              throw py::value_error(fmt::format("Circuit.tick_many: row {}: {} (rows before it were ticked)", bad_row,
                                                cerebellum::describe(bad)));
            return out;
          },
          py::arg("mf"), py::arg("teach"), py::arg("errors"),
          "tick() for every row: mf (T, D), teach (T, N), errors (T, N, C) -> outputs (T, N); GIL released.")
      .def("reset", &Circuit::reset, "Back to the untrained state (weights and signals zero).")
      .def_property("learning", &Circuit::learning, &Circuit::set_learning, "run-time learning gate")
      .def_property_readonly(
          "parameters", [](const Circuit& c) { return c.parameters(); }, "a copy of the configuration")
      .def_property_readonly(
          "ticks", [](const Circuit& c) { return c.state().ticks; }, "accepted ticks")
      .def_property_readonly(
          "granular_type",
          [](const Circuit& c) {
            return c.granular_layer() ? std::string(c.granular_layer()->type()) : std::string("external");
          },
          "type of the granular layer")
      .def("save", &Circuit::save, py::arg("path"), "Writes configuration and state atomically (binary, checksummed).")
      .def("load_state", &Circuit::load_state, py::arg("path"),
           "Restores a state written by save (OSError if it belongs to another configuration or is damaged).")
      .def(
          "state_bytes", [](const Circuit& c) { return to_bytes(c.state_bytes()); }, "What save writes, as bytes.")
      .def(
          "load_state_bytes", [](Circuit& c, const py::bytes& b) { c.load_state_bytes(std::string(b), "<bytes>"); },
          py::arg("data"))
      .def(py::pickle([](const Circuit& c) { return py::make_tuple(c.parameters(), to_bytes(c.state_bytes())); },
                      [](const py::tuple& t) {
                        Circuit c(t[0].cast<CircuitParameters>());
                        c.load_state_bytes(t[1].cast<std::string>(), "<pickle>");
                        return c;
                      }))
      .def("__copy__", [](const Circuit& c) { return c; })
      .def("__deepcopy__", [](const Circuit& c, py::dict) { return c; });
  def_state_views(circuit, [](py::handle self) -> const CircuitState& { return self.cast<const Circuit&>().state(); });

  py::class_<Network>(m, "Network", "M circuits, one per internal model, saved together (docs/model.md §3).")
      .def(py::init([](const py::list& circuits) {
             std::vector<CircuitParameters> ps;
             for (auto c : circuits) ps.push_back(circuit_parameters_from(c));
             return Network(ps);
           }),
           py::arg("circuits"))
      .def("__len__", &Network::size)
      .def(
          "__getitem__",
          [](Network& n, int i) -> Circuit& {
            if (i < 0) i += n.size();
            if (i < 0 || i >= n.size()) throw py::index_error("circuit index out of range");
            return n.circuit(i);
          },
          py::return_value_policy::reference_internal)
      .def("reset", &Network::reset)
      .def("save", &Network::save, py::arg("path"))
      .def("load_state", &Network::load_state, py::arg("path"))
      .def("state_bytes", [](const Network& n) { return to_bytes(n.state_bytes()); })
      .def("load_state_bytes", [](Network& n, const py::bytes& b) { n.load_state_bytes(std::string(b), "<bytes>"); })
      .def(py::pickle(
          [](const Network& n) {
            py::list ps;
            for (int i = 0; i < n.size(); ++i) ps.append(n.circuit(i).parameters());
            return py::make_tuple(ps, to_bytes(n.state_bytes()));
          },
          [](const py::tuple& t) {
            std::vector<CircuitParameters> ps;
            for (auto p : t[0]) ps.push_back(p.cast<CircuitParameters>());
            Network n(ps);
            n.load_state_bytes(t[1].cast<std::string>(), "<pickle>");
            return n;
          }));
}

}  // namespace mcnn::python
