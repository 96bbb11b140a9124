// mcnn.plants: any registered plant type (pendulum, two_link_arm, joint_chain, mujoco, ...) built from a
// `plant:` section given as a dict or YAML file.
#include "bindings.hpp"

#include "mcnn/io/atomic_file.hpp"
#include "mcnn/plants/plant_registry.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

namespace mcnn::python {

namespace {

/// A plant with what it was built from (for pickling) and what it reports about itself.
struct PlantHandle {
  std::unique_ptr<plants::Plant> plant;
  py::object config;  // the section as a dict
  std::string type;
  Eigen::VectorXd effort_limit;
  Eigen::VectorXd signal_values;
};

std::unique_ptr<PlantHandle> make_plant(py::handle config) {
  const ConfigSource c = config_source(config, "a plant configuration");
  const io::YamlReader rd(c.where);
  plants::PlantFactory f = plants::plant_from_yaml(rd, c.root, c.dir);
  auto h = std::make_unique<PlantHandle>();
  h->plant = f.make();
  h->config = from_yaml(c.root);
  // A file's relative paths (e.g. a MuJoCo model) are relative to it: remember where it was.
  if (!c.path.empty() && py::isinstance<py::dict>(h->config)) h->config["_dir"] = c.dir;
  h->type = c.root["type"].as<std::string>();
  h->effort_limit = f.effort_limit;
  h->signal_values = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(h->plant->signal_names().size()));
  h->plant->reset(0);
  return h;
}

std::unique_ptr<PlantHandle> plant_from_pickle(py::object config) {
  py::object cfg = config;
  if (py::isinstance<py::dict>(config) && config.contains("_dir")) {
    py::dict d = py::dict(config);
    const std::string dir = d["_dir"].cast<std::string>();
    d.attr("pop")("_dir");
    if (d.contains("model")) {
      const std::string model = d["model"].cast<std::string>();
      if (!model.empty() && model[0] != '/') d["model"] = dir.empty() ? model : dir + "/" + model;
    }
    cfg = d;
  }
  return make_plant(cfg);
}

}  // namespace

void bind_plants(py::module_& root) {
  py::module_ m = root.def_submodule("plants", "Simulated robots: analytic rigid-body plants and MuJoCo models.");

  py::class_<PlantHandle>(m, "Plant", R"doc(
A simulated plant. Plant(config): a `plant:` section of an experiment file as a dict or YAML file,
e.g. {"type": "pendulum"} or {"type": "mujoco", "model": "arm.xml", "joints": ["shoulder"]}; a dict's
relative paths start from the working directory. The shortcuts Pendulum(**settings),
TwoLinkArm(**settings), JointChain(**settings) and MujocoPlant(model, **settings) fill in the type.

reset(seed) draws the initial state; step(tau, dt) applies τ (N,) for dt seconds; q and qdot are
read-only numpy views of the state, updated in place by step.)doc")
      .def(py::init(&make_plant), py::arg("config"))
      .def_property_readonly("type", [](const PlantHandle& h) { return h.type; })
      .def_property_readonly("joints", [](const PlantHandle& h) { return h.plant->joints(); })
      .def_property_readonly(
          "effort_limit", [](const PlantHandle& h) { return h.effort_limit; },
          "|τ| limits per joint where the plant has them (an empty array otherwise)")
      .def(
          "reset", [](PlantHandle& h, std::uint64_t seed) { h.plant->reset(seed); }, py::arg("seed") = 0,
          "Back to the initial state; the seed draws any random part of it.")
      .def(
          "step",
          [](PlantHandle& h, py::handle tau, double dt) {
            if (!(dt > 0.0) || !std::isfinite(dt))
              throw py::value_error(fmt::format("dt must be finite and > 0 (got {})", dt));
            const auto ta = vector_arg(tau, h.plant->joints(), "tau");
            const Eigen::Map<const Eigen::VectorXd> t = map_vector(ta);
            if (!t.allFinite()) throw py::value_error("tau contains NaN or inf");
            h.plant->step(t, dt);
          },
          py::arg("tau"), py::arg("dt"), "Applies the torques τ (zero-order hold) for dt seconds.")
      .def_property_readonly(
          "q", [](py::object self) { return view(self.cast<const PlantHandle&>().plant->q(), self); },
          "joint positions [rad] (read-only view)")
      .def_property_readonly(
          "qdot", [](py::object self) { return view(self.cast<const PlantHandle&>().plant->qdot(), self); },
          "joint velocities [rad/s] (read-only view)")
      .def_property_readonly(
          "time", [](const PlantHandle& h) { return h.plant->time(); }, "simulated time since reset [s]")
      .def_property_readonly(
          "signals",
          [](PlantHandle& h) {
            h.plant->signals(h.signal_values);
            py::dict d;
            const auto names = h.plant->signal_names();
            for (std::size_t i = 0; i < names.size(); ++i)
              d[py::str(names[i])] = h.signal_values[static_cast<Eigen::Index>(i)];
            return d;
          },
          "the plant's extra ground-truth signals now, {name: value} (e.g. energy, ball drops)")
      .def(
          "save_state", [](const PlantHandle& h) { return to_bytes(h.plant->save_state()); },
          "The complete mutable state as bytes (NotImplementedError for a plant that cannot save it).")
      .def(
          "restore_state",
          [](PlantHandle& h, const py::bytes& b) { h.plant->restore_state(std::string(b), "<bytes>"); },
          py::arg("data"), "Inverse of save_state: stepping then continues bit for bit.")
      .def(
          "save",
          [](const PlantHandle& h, const std::string& path) { io::write_file_atomically(path, h.plant->save_state()); },
          py::arg("path"), "save_state() written to a file atomically.")
      .def(
          "load", [](PlantHandle& h, const std::string& path) { h.plant->restore_state(io::read_file(path), path); },
          py::arg("path"), "restore_state() from a file written by save (OSError for another plant's or damaged data).")
      .def(py::pickle([](const PlantHandle& h) { return py::make_tuple(h.config, to_bytes(h.plant->save_state())); },
                      [](const py::tuple& t) {
                        auto h = plant_from_pickle(t[0]);
                        h->plant->restore_state(t[1].cast<std::string>(), "<pickle>");
                        return h;
                      }))
      .def("__repr__", [](const PlantHandle& h) {
        return fmt::format("<mcnn.plants.Plant {} with {} joints at t = {} s>", h.type, h.plant->joints(),
                           h.plant->time());
      });

  m.def("plant_types", &plants::plant_type_names, "The registered plant types.");
}

}  // namespace mcnn::python
