// mcnn.control: planners (built in from a dict, or a Python subclass of Planner) and the
// CerebellarController (PID + circuits, docs/model.md §5).
#include "bindings.hpp"
#include "control_bindings.hpp"

#include "mcnn/control/controller_config_yaml.hpp"
#include "mcnn/control/planner_registry.hpp"
#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/io/atomic_file.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <limits>

namespace mcnn::python {

void PythonPlanner::sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qdot) const noexcept {
  py::gil_scoped_acquire gil;
  try {
    const py::function f = py::get_override(static_cast<const control::Planner*>(this), "sample");
    if (!f) throw py::type_error("a Python Planner must define sample(self, t) -> (q, qdot)");
    const py::object r = f(t);
    if (!py::isinstance<py::tuple>(r) || py::len(r) != 2)
      throw py::type_error("Planner.sample(t) must return a tuple (q, qdot)");
    const auto qa = vector_arg(r.cast<py::tuple>()[0], joints_, "Planner.sample(t)[0] (q)");
    const auto va = vector_arg(r.cast<py::tuple>()[1], joints_, "Planner.sample(t)[1] (qdot)");
    q = map_vector(qa);
    qdot = map_vector(va);
  } catch (py::error_already_set& e) {
    if (!error_) error_.emplace(std::move(e));
    q.setConstant(std::numeric_limits<double>::quiet_NaN());
    qdot.setConstant(std::numeric_limits<double>::quiet_NaN());
  } catch (const py::builtin_exception& e) {
    if (!error_) {
      e.set_error();
      error_.emplace();
    }
    q.setConstant(std::numeric_limits<double>::quiet_NaN());
    qdot.setConstant(std::numeric_limits<double>::quiet_NaN());
  } catch (const std::exception& e) {
    if (!error_) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
      error_.emplace();
    }
    q.setConstant(std::numeric_limits<double>::quiet_NaN());
    qdot.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
}

void PythonPlanner::raise_pending() const {
  if (!error_) return;
  py::error_already_set e = std::move(*error_);
  error_.reset();
  throw e;
}

namespace {

using control::CerebellarController;
using control::ControllerParameters;

std::shared_ptr<control::Planner> planner_from(py::handle config, int joints) {
  const ConfigSource c = config_source(config, "a reference");
  const io::YamlReader rd(c.where);
  return std::const_pointer_cast<control::Planner>(control::planner_from_yaml(rd, c.root, joints, c.dir));
}

/// A controller together with what it was built from (for pickling) and the Python planner it calls.
struct Controller {
  Controller(ControllerParameters p, std::shared_ptr<control::Planner> reference_planner, py::object reference_config)
      : controller(std::move(p), reference_planner),
        planner(std::move(reference_planner)),
        reference(std::move(reference_config)) {}
  CerebellarController controller;
  std::shared_ptr<control::Planner> planner;
  py::object reference;          // the reference's dict (for pickling) or the Python planner object itself
  py::object controller_config;  // the controller section as a dict (for pickling)
  /// N and the configured period pid.dt, read from the controller's parameters (not stored twice).
  int joints() const { return controller.parameters().joints(); }
  double dt() const { return controller.parameters().pid.dt; }

  void raise_planner_error() const {
    if (const auto* p = dynamic_cast<const PythonPlanner*>(planner.get())) p->raise_pending();
  }
};

std::unique_ptr<Controller> make_controller(py::handle controller, py::handle reference, int joints, double dt) {
  if (joints < 1) throw py::value_error(fmt::format("joints must be >= 1 (got {})", joints));
  if (!(dt > 0.0) || !std::isfinite(dt)) throw py::value_error(fmt::format("dt must be finite and > 0 (got {})", dt));
  std::shared_ptr<control::Planner> planner;
  py::object ref_config;
  if (py::isinstance<control::Planner>(reference)) {
    planner = reference.cast<std::shared_ptr<control::Planner>>();
    ref_config = py::reinterpret_borrow<py::object>(reference);
  } else {
    planner = planner_from(reference, joints);
    ref_config = from_yaml(config_source(reference, "a reference").root);
  }
  const ConfigSource c = config_source(controller, "a controller configuration");
  const io::YamlReader rd(c.where);
  ControllerParameters p = control::controller_parameters_from_yaml(rd, c.root, joints, dt);
  auto out = std::make_unique<Controller>(std::move(p), planner, ref_config);
  out->controller_config = from_yaml(c.root);
  return out;
}

}  // namespace

void bind_control(py::module_& root) {
  py::module_ m =
      root.def_submodule("control", "The PID, reference planners and the cerebellar controller (docs/model.md §4–5).");

  py::class_<control::Planner, PythonPlanner, std::shared_ptr<control::Planner>>(m, "Planner", R"doc(
A reference trajectory q_r(t), q̇_r(t). Subclass it in Python:

    class Circle(mcnn.control.Planner):
        def __init__(self):
            super().__init__(joints=2, period=4.0)
        def sample(self, t):
            return np.array([...]), np.array([...])

sample(t) is then called from the controller on every tick, with the GIL: its cost per tick is
Python's (about a microsecond or more), not the C++ planners'. An exception raised in it stops
the update that called it and is raised again from CerebellarController.update.
Built-in planners come from mcnn.control.planner(config, joints).)doc")
      .def(py::init_alias<int, double>(), py::arg("joints"), py::arg("period") = 0.0)
      .def_property_readonly("joints", &control::Planner::joints)
      .def_property_readonly("period", &control::Planner::period, "the reference's period [s], 0 if it has none")
      .def(
          "sample",
          [](const control::Planner& p, double t) {
            Eigen::VectorXd q(p.joints()), qd(p.joints());
            p.sample(t, q, qd);
            if (const auto* py_planner = dynamic_cast<const PythonPlanner*>(&p)) py_planner->raise_pending();
            return py::make_tuple(q, qd);
          },
          py::arg("t"), "(q_r(t), q̇_r(t)), one entry per joint.")
      .def("__reduce__", [](py::object self) {
        const auto& p = self.cast<const control::Planner&>();
        if (!dynamic_cast<const PythonPlanner*>(&p))
          throw py::type_error("a built-in planner is pickled through its configuration: keep the reference's dict");
        py::object state = py::hasattr(self, "__dict__") ? self.attr("__dict__") : py::dict();
        return py::make_tuple(py::module_::import("mcnn.control").attr("_restore_planner"),
                              py::make_tuple(py::type::of(self), p.joints(), p.period(), state));
      });

  m.def("planner", &planner_from, py::arg("config"), py::arg("joints"), R"doc(
A built-in planner from a `reference:` section (a dict or YAML file), e.g.
{"type": "sinusoid", "amplitude": [0.4, 0.5], "frequency": 0.25, "offset": [-1.0, 0.5]}.)doc");
  m.def("planner_types", &control::planner_type_names, "The registered reference types.");

  m.def(
      "circuit_parameters",
      [](py::handle section, int joints, double dt) {
        if (joints < 1) throw py::value_error(fmt::format("joints must be >= 1 (got {})", joints));
        if (!(dt > 0.0)) throw py::value_error(fmt::format("dt must be > 0 (got {})", dt));
        const ConfigSource s = config_source(section, "a controller section");
        const control::ControllerParameters p =
            control::controller_parameters_from_yaml(io::YamlReader(s.where), s.root, joints, dt);
        py::dict d;
        d["inverse"] = p.uses(control::CircuitRole::inverse) ? py::cast(p.inverse_circuit) : py::none();
        d["forward"] = p.uses(control::CircuitRole::forward) ? py::cast(p.forward_circuit) : py::none();
        return d;
      },
      py::arg("controller"), py::arg("joints"), py::arg("dt"), R"doc(
The circuit parameters a `controller:` section (a dict or YAML file) gives for `joints` joints and
the control period dt, as read for an experiment, without building a plant or a controller:
{"inverse": CircuitParameters or None, "forward": ...} (None where the architecture has no such
circuit). Raises ConfigError naming the key.)doc");

  py::class_<Controller> c(m, "CerebellarController", R"doc(
A weak PID corrected by inverse and/or forward cerebellar circuits (architectures I–IV, docs/model.md §5).

CerebellarController(controller, reference, joints, dt): `controller` is the controller section of an
experiment file (dict or YAML file: architecture, pid, learn_start, correct_start, inverse, forward),
`reference` a reference section (dict / file) or a Planner, dt the control period [s].
CerebellarController.from_experiment(experiment) takes both from an experiment (file or dict).

update(t, dt, q, qdot) -> tau every control period. The signals of the last update (q_r, epsilon,
tau_fb, dtau_c, ..., tau_tot) are read-only numpy views of the C++ state.)doc");
  c.def(py::init(&make_controller), py::arg("controller"), py::arg("reference"), py::arg("joints"), py::arg("dt"),
        py::keep_alive<1, 3>())
      .def_static(
          "from_experiment",
          [](py::handle experiment) {
            const ConfigSource s = config_source(experiment, "an experiment");
            const experiments::ExperimentConfig x = s.path.empty()
                                                        ? experiments::experiment_from_yaml(s.root, s.where, s.dir)
                                                        : experiments::load_experiment(s.path);
            const YAML::Node doc = YAML::Load(x.resolved_yaml);
            auto out = std::make_unique<Controller>(
                x.controller, std::const_pointer_cast<control::Planner>(x.reference), from_yaml(doc["reference"]));
            out->controller_config = from_yaml(doc["controller"]);
            return out;
          },
          py::arg("experiment"), "The controller and reference of an experiment (a file or a dict).")
      .def(
          "update",
          [](Controller& self, double t, double dt, py::handle q, py::handle qdot) {
            const int N = self.joints();
            const auto qa = vector_arg(q, N, "q");
            const auto va = vector_arg(qdot, N, "qdot");
            py::array_t<double> tau(N);
            Eigen::Map<Eigen::VectorXd> tm(tau.mutable_data(), N);
            const control::ControllerStatus s = self.controller.update(t, dt, map_vector(qa), map_vector(va), tm);
            self.raise_planner_error();
            if (!control::succeeded(s)) {
              if (s == control::ControllerStatus::circuit_rejected)
                throw py::value_error(fmt::format("CerebellarController.update: the {} circuit rejected its tick: {}",
                                                  self.controller.failure().circuit,
                                                  cerebellum::describe(self.controller.failure().status)));
              throw py::value_error(fmt::format("CerebellarController.update: {}", control::describe(s)));
            }
            return tau;
          },
          py::arg("t"), py::arg("dt"), py::arg("q"), py::arg("qdot"),
          "One control period of length dt [s] at time t with the measured q, q̇ (N,): returns τ_tot (N,).")
      .def(
          "reset", [](Controller& self) { self.controller.reset(); }, "Back to the state after construction.")
      .def_property_readonly("joints", [](const Controller& self) { return self.joints(); })
      .def_property_readonly(
          "dt", [](const Controller& self) { return self.dt(); }, "the configured control period [s]")
      .def_property_readonly(
          "architecture",
          [](const Controller& self) { return control::to_string(self.controller.parameters().architecture); })
      .def_property_readonly(
          "learning", [](const Controller& self) { return self.controller.signals().learning; },
          "the circuits learned in the last update")
      .def_property_readonly(
          "correcting", [](const Controller& self) { return self.controller.signals().correcting; },
          "corrections were applied in the last update")
      .def_property_readonly(
          "inverse_circuit", [](const Controller& self) { return self.controller.inverse_circuit(); },
          py::return_value_policy::reference_internal,
          "the inverse circuit (None without one); do not tick it yourself")
      .def_property_readonly(
          "forward_circuit", [](const Controller& self) { return self.controller.forward_circuit(); },
          py::return_value_policy::reference_internal,
          "the forward circuit (None without one); do not tick it yourself")
      .def_property_readonly(
          "parameters",
          [](const Controller& self) {
            return py::module_::import("json").attr("loads")(
                control::controller_parameters_json(self.controller.parameters()));
          },
          "The configuration in use, fully resolved (architecture, PID, times, circuits), as a dict.")
      .def(
          "parameters_json",
          [](const Controller& self) { return control::controller_parameters_json(self.controller.parameters()); },
          "The configuration as canonical JSON (what a state is checked against).")
      .def(
          "save_state", [](const Controller& self) { return to_bytes(self.controller.save_state()); },
          "The complete state as versioned, checksummed bytes.")
      .def(
          "restore_state",
          [](Controller& self, const py::bytes& b) { self.controller.restore_state(std::string(b), "<bytes>"); },
          py::arg("data"),
          "Inverse of save_state (OSError for another configuration or damaged data; nothing changes then).")
      .def(
          "save",
          [](const Controller& self, const std::string& path) {
            io::write_file_atomically(path, self.controller.save_state());
          },
          py::arg("path"), "save_state() written to a file atomically.")
      .def(
          "load",
          [](Controller& self, const std::string& path) { self.controller.restore_state(io::read_file(path), path); },
          py::arg("path"), "restore_state() from a file written by save.")
      .def(py::pickle(
          [](const Controller& self) {
            return py::make_tuple(self.controller_config, self.reference, self.joints(), self.dt(),
                                  to_bytes(self.controller.save_state()));
          },
          [](const py::tuple& t) {
            auto out = make_controller(t[0], t[1], t[2].cast<int>(), t[3].cast<double>());
            out->controller.restore_state(t[4].cast<std::string>(), "<pickle>");
            return out;
          }));
  py::list signal_names;
  for (const auto& s : control::ControllerSignals::fields()) signal_names.append(std::string(s.name));
  c.attr("_signals") = py::tuple(signal_names);
  for (const auto& s : control::ControllerSignals::fields()) {
    const std::string name(s.name), doc = fmt::format("{} [{}] of the last update (read-only view)", s.doc, s.unit);
    const auto member = s.member;
    c.def_property_readonly(
        name.c_str(),
        [member](py::object self) { return view(self.cast<const Controller&>().controller.signals().*member, self); },
        doc.c_str());
  }
}

}  // namespace mcnn::python
