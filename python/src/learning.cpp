// mcnn.learning: LwprParameters (attributes from its field table) and Lwpr.
#include "bindings.hpp"
#include "field_properties.hpp"

#include "mcnn/learning/lwpr.hpp"
#include "mcnn/learning/lwpr_config_yaml.hpp"
#include "mcnn/learning/rff_rls.hpp"
#include "mcnn/learning/rff_rls_config_yaml.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

namespace mcnn::python {

namespace {

using learning::Lwpr;
using learning::LwprParameters;
using learning::LwprStatus;

/// Raises ValueError for a rejected call (the model is unchanged then).
void check(LwprStatus s, const char* call) {
  if (!learning::succeeded(s)) throw py::value_error(fmt::format("Lwpr.{}: {}", call, learning::describe(s)));
}

/// Parameters for n_in → n_out with the settings of a dict or YAML file applied (reference names).
LwprParameters parameters_from(int n_in, int n_out, py::handle settings) {
  if (n_in < 1 || n_out < 1)
    throw py::value_error(fmt::format("n_in and n_out must be >= 1 (got {}, {})", n_in, n_out));
  LwprParameters p = LwprParameters::defaults(n_in, n_out);
  if (!settings.is_none()) {
    const ConfigSource c = config_source(settings, "settings");
    learning::apply_lwpr_yaml(c.root, p, c.where);
  }
  return p;
}

/// Random-feature RLS parameters for n_in → n_out with the settings of a dict or YAML file applied.
learning::RffRlsParameters rff_parameters_from(int n_in, int n_out, py::handle settings) {
  if (n_in < 1 || n_out < 1)
    throw py::value_error(fmt::format("n_in and n_out must be >= 1 (got {}, {})", n_in, n_out));
  learning::RffRlsParameters p = learning::RffRlsParameters::defaults(n_in, n_out);
  if (!settings.is_none()) {
    const ConfigSource c = config_source(settings, "settings");
    learning::apply_rff_rls_yaml(c.root, p, c.where);
  }
  return p;
}

/// Raises ValueError for a rejected RffRls call.
void check_rff(LwprStatus s, const char* call) {
  if (!learning::succeeded(s)) throw py::value_error(fmt::format("RffRls.{}: {}", call, learning::describe(s)));
}

void bind_rff_rls(py::module_& m) {
  using learning::RffRls;
  using learning::RffRlsParameters;
  py::class_<RffRlsParameters> params(m, "RffRlsParameters", R"doc(
Configuration of a random-feature RLS model (docs/model.md §2.3): F random Fourier features of a
Gaussian kernel with per-input length scales, exact recursive least squares with forgetting, and the
calibration rule for what is left at 0. Attributes are the fields of the C++ table (bounds checked).

RffRlsParameters(n_in, n_out, settings=None): defaults, then the keys of `settings` (a dict or a YAML
file with the keys of `mcnn learn --model rff_rls --config`, e.g. {"features": 200}).)doc");
  params.def(py::init(&rff_parameters_from), py::arg("n_in"), py::arg("n_out"), py::arg("settings") = py::none())
      .def("validate", &RffRlsParameters::validate, "Raises ValueError naming the first setting out of range.")
      .def("__copy__", [](const RffRlsParameters& p) { return p; })
      .def("__deepcopy__", [](const RffRlsParameters& p, py::dict) { return p; });
  def_fields<RffRlsParameters>(params, {"n_in", "n_out"});

  py::class_<RffRls>(m, "RffRls", R"doc(
A random-feature RLS model (after I-SSGP, Gijsberts & Metta 2013; docs/model.md §2.3): ŷ(x) = μ + σ ⊙ Wᵀφ(x)
with φ the random Fourier features shared by all outputs and W the exact regularised least-squares
solution, updated one sample at a time at a constant cost.

RffRls(n_in, n_out, settings=None) or RffRls(parameters). Wrong shapes, NaN or inf are ValueErrors and
leave the model unchanged.)doc")
      .def(py::init([](int n_in, int n_out, py::handle settings) {
             return RffRls(rff_parameters_from(n_in, n_out, settings));
           }),
           py::arg("n_in"), py::arg("n_out"), py::arg("settings") = py::none())
      .def(py::init<RffRlsParameters>(), py::arg("parameters"))
      .def_property_readonly("n_in", &RffRls::n_in, "number of inputs")
      .def_property_readonly("n_out", &RffRls::n_out, "number of outputs")
      .def_property_readonly("parameters", &RffRls::parameters, "a copy of the settings in use")
      .def_property_readonly("calibrated", &RffRls::calibrated, "whether the calibration samples are in")
      .def_property_readonly("length_scale", &RffRls::length_scale, "the length scales in use (0: not yet set)")
      .def_property_readonly(
          "length_scale_rule_applied",
          [](const RffRls& r) { return std::string(mcnn::io::enum_name(r.length_scale_rule_applied())); },
          "the rule the length scales came from: the one asked for, or 'median' when the marginal-likelihood fit "
          "ran out of memory")
      .def_property_readonly("output_mean", &RffRls::output_mean, "μ")
      .def_property_readonly("output_scale", &RffRls::output_scale, "σ")
      .def_property_readonly("samples_learned", &RffRls::samples_learned, "samples in W so far")
      .def_property_readonly("weights", &RffRls::weights, "W (F × n_out)")
      .def(
          "features",
          [](const RffRls& r, py::handle x) {
            const auto xa = vector_arg(x, r.n_in(), "x");
            return r.features(map_vector(xa));
          },
          py::arg("x"), "φ(x) (F entries) of a calibrated model.")
      .def(
          "update",
          [](RffRls& r, py::handle x, py::handle y) {
            const auto xa = vector_arg(x, r.n_in(), "x");
            const auto ya = vector_arg(y, r.n_out(), "y");
            check_rff(r.update(map_vector(xa), map_vector(ya)), "update");
          },
          py::arg("x"), py::arg("y"), "One online learning step on the sample (x, y).")
      .def(
          "predict",
          [](const RffRls& r, py::handle x) {
            const auto xa = vector_arg(x, r.n_in(), "x");
            py::array_t<double> y(r.n_out());
            Eigen::Map<Eigen::VectorXd> ym(y.mutable_data(), r.n_out());
            check_rff(r.predict(map_vector(xa), ym), "predict");
            return y;
          },
          py::arg("x"), "ŷ(x) (the running mean of the outputs while calibrating).")
      .def(
          "save", [](const RffRls& r, const std::string& path) { r.save(path); }, py::arg("path"),
          "Writes the model atomically (versioned, checksummed binary format).")
      .def_static("load", &RffRls::load, py::arg("path"), "Reads a model written by save.")
      .def(
          "to_bytes", [](const RffRls& r) { return to_bytes(r.to_binary()); }, "The binary format as bytes.")
      .def_static(
          "from_bytes", [](const py::bytes& b) { return RffRls::from_binary(std::string(b), "<bytes>"); },
          py::arg("data"), "A model from to_bytes() (OSError for damaged data).")
      .def(py::pickle([](const RffRls& r) { return to_bytes(r.to_binary()); },
                      [](const py::bytes& b) { return RffRls::from_binary(std::string(b), "<pickle>"); }))
      .def("__copy__", [](const RffRls& r) { return r; })
      .def("__deepcopy__", [](const RffRls& r, py::dict) { return r; })
      .def("__repr__", [](const RffRls& r) {
        return fmt::format("<mcnn.learning.RffRls {} -> {}, {} features, {} samples learned>", r.n_in(), r.n_out(),
                           r.parameters().features, r.samples_learned());
      });
}

}  // namespace

void bind_learning(py::module_& root) {
  py::module_ m = root.def_submodule(
      "learning", "The granular layer's regressors: LWPR (docs/model.md §1) and random-feature RLS (§2.3).");
  bind_rff_rls(m);

  py::class_<LwprParameters> params(m, "LwprParameters", R"doc(
Configuration of an LWPR model with n_in inputs and n_out outputs, with the reference library's names
and defaults (Klanke, Vijayakumar & Schaal, JMLR 2008). Every attribute is a field of the C++ table
(docs/model.md §1): assigning checks its bounds (ValueError); sizes are checked when a model is built.

LwprParameters(n_in, n_out, settings=None): defaults, then the keys of `settings` (a dict or the path
of a YAML file with the keys of `mcnn learn --config`, e.g. {"init_D": 50, "w_gen": 0.2}).)doc");
  params.def(py::init(&parameters_from), py::arg("n_in"), py::arg("n_out"), py::arg("settings") = py::none())
      .def("validate", &LwprParameters::validate,
           "Raises ValueError naming the first setting out of range (sizes, bounds, init_D positive definite).")
      .def(py::pickle(
          [](const LwprParameters& p) {
            // by value, through the field table
            py::dict d;
            py::object self = py::cast(p);
            for (auto name : self.attr("_fields")) d[name] = self.attr(name);
            return d;
          },
          [](const py::dict& d) {
            LwprParameters p = LwprParameters::defaults(d["n_in"].cast<int>(), d["n_out"].cast<int>());
            py::object self = py::cast(p);
            for (auto kv : d) {
              const std::string k = kv.first.cast<std::string>();
              if (k != "n_in" && k != "n_out") self.attr(kv.first) = kv.second;
            }
            return self.cast<LwprParameters>();
          }))
      .def("__copy__", [](const LwprParameters& p) { return p; })
      .def("__deepcopy__", [](const LwprParameters& p, py::dict) { return p; });
  def_fields<LwprParameters>(params, {"n_in", "n_out"});

  py::class_<Lwpr>(m, "Lwpr", R"doc(
An LWPR model (Vijayakumar, D'Souza & Schaal 2005): per output a set of receptive fields, each a local
linear model fitted by incremental weighted PLS, weighted by a Gaussian (or bisquare) kernel; the
prediction is the activation-weighted mean of the trustworthy local models (docs/model.md §1).

Lwpr(n_in, n_out, settings=None) or Lwpr(parameters). Inputs are float64 vectors (anything numpy can
convert); a wrong shape is a ValueError naming the argument, NaN or inf a ValueError and the model is
left unchanged. Each call runs the real-time C++ code without copying a float64 input.)doc")
      .def(py::init(
               [](int n_in, int n_out, py::handle settings) { return Lwpr(parameters_from(n_in, n_out, settings)); }),
           py::arg("n_in"), py::arg("n_out"), py::arg("settings") = py::none())
      .def(py::init<LwprParameters>(), py::arg("parameters"))
      .def_property_readonly("n_in", &Lwpr::n_in, "number of inputs")
      .def_property_readonly("n_out", &Lwpr::n_out, "number of outputs")
      .def_property(
          "parameters", [](const Lwpr& l) { return l.parameters(); },
          [](Lwpr& l, const LwprParameters& p) { l.set_parameters(p); },
          "A copy of the settings in use. Assigning replaces them and keeps the learned fields "
          "(C++ Lwpr::set_parameters: n_in, n_out and, once trained, diag_only must stay).")
      .def(
          "update",
          [](Lwpr& l, py::handle x, py::handle y) {
            const auto xa = vector_arg(x, l.n_in(), "x");
            const auto ya = vector_arg(y, l.n_out(), "y");
            check(l.update(map_vector(xa), map_vector(ya)), "update");
          },
          py::arg("x"), py::arg("y"), "One online learning step on the sample (x, y).")
      .def(
          "predict",
          [](const Lwpr& l, py::handle x, double cutoff) {
            const auto xa = vector_arg(x, l.n_in(), "x");
            py::array_t<double> y(l.n_out());
            Eigen::Map<Eigen::VectorXd> ym(y.mutable_data(), l.n_out());
            check(l.predict(map_vector(xa), ym, cutoff), "predict");
            return y;
          },
          py::arg("x"), py::arg("cutoff") = 0.001,
          "ŷ(x) over the trustworthy fields with activation w > cutoff (0 where none is active).")
      .def(
          "predict_max_w",
          [](const Lwpr& l, py::handle x, double cutoff) {
            const auto xa = vector_arg(x, l.n_in(), "x");
            py::array_t<double> y(l.n_out()), w(l.n_out());
            Eigen::Map<Eigen::VectorXd> ym(y.mutable_data(), l.n_out()), wm(w.mutable_data(), l.n_out());
            check(l.predict(map_vector(xa), ym, wm, cutoff), "predict_max_w");
            return py::make_tuple(y, w);
          },
          py::arg("x"), py::arg("cutoff") = 0.001,
          "(ŷ, max_k w_k): the prediction and the largest activation per output.")
      .def(
          "predict_conf",
          [](const Lwpr& l, py::handle x, double cutoff) {
            const auto xa = vector_arg(x, l.n_in(), "x");
            py::array_t<double> y(l.n_out()), s(l.n_out());
            Eigen::Map<Eigen::VectorXd> ym(y.mutable_data(), l.n_out()), sm(s.mutable_data(), l.n_out());
            check(l.predict_with_confidence(map_vector(xa), ym, sm, cutoff), "predict_conf");
            return py::make_tuple(y, s);
          },
          py::arg("x"), py::arg("cutoff") = 0.001,
          "(ŷ, σ): the prediction and its confidence bound per output (σ = inf where no field is active).")
      .def(
          "predict_J",
          [](const Lwpr& l, py::handle x, double cutoff) {
            const auto xa = vector_arg(x, l.n_in(), "x");
            py::array_t<double> y(l.n_out());
            Eigen::Map<Eigen::VectorXd> ym(y.mutable_data(), l.n_out());
            Eigen::MatrixXd J(l.n_out(), l.n_in());
            check(l.predict_with_jacobian(map_vector(xa), ym, J, cutoff), "predict_J");
            return py::make_tuple(y, J);
          },
          py::arg("x"), py::arg("cutoff") = 0.001, "(ŷ, J): the prediction and the Jacobian ∂ŷ/∂x (n_out × n_in).")
      .def(
          "update_many",
          [](Lwpr& l, py::handle X, py::handle Y) {
            const auto xa = as_doubles(X, "X");
            const auto ya = as_doubles(Y, "Y");
            if (xa.ndim() != 2 || xa.shape(1) != l.n_in() || ya.ndim() != 2 || ya.shape(1) != l.n_out() ||
                xa.shape(0) != ya.shape(0))
              throw py::value_error(
                  fmt::format("X and Y must have shapes (rows, {}) and (rows, {})", l.n_in(), l.n_out()));
            const Eigen::Index rows = xa.shape(0);
            LwprStatus bad = LwprStatus::ok;
            Eigen::Index bad_row = -1;
            {
              py::gil_scoped_release release;
              for (Eigen::Index r = 0; r < rows && bad_row < 0; ++r) {
                const LwprStatus s = l.update(Eigen::Map<const Eigen::VectorXd>(xa.data() + r * l.n_in(), l.n_in()),
                                              Eigen::Map<const Eigen::VectorXd>(ya.data() + r * l.n_out(), l.n_out()));
                if (!learning::succeeded(s)) bad = s, bad_row = r;
              }
            }
            if (bad_row >= 0)
              throw py::value_error(fmt::format("Lwpr.update_many: row {}: {} (rows before it were learned)", bad_row,
                                                learning::describe(bad)));
          },
          py::arg("X"), py::arg("Y"), "update() on every row of X (rows × n_in) and Y (rows × n_out), GIL released.")
      .def(
          "predict_many",
          [](const Lwpr& l, py::handle X, double cutoff) {
            const auto xa = as_doubles(X, "X");
            if (xa.ndim() != 2 || xa.shape(1) != l.n_in())
              throw py::value_error(fmt::format("X must have shape (rows, {})", l.n_in()));
            const Eigen::Index rows = xa.shape(0);
            py::array_t<double> Y({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(l.n_out())});
            double* y = Y.mutable_data();
            LwprStatus bad = LwprStatus::ok;
            {
              py::gil_scoped_release release;
              for (Eigen::Index r = 0; r < rows; ++r) {
                Eigen::Map<Eigen::VectorXd> yr(y + r * l.n_out(), l.n_out());
                const LwprStatus s =
                    l.predict(Eigen::Map<const Eigen::VectorXd>(xa.data() + r * l.n_in(), l.n_in()), yr, cutoff);
                if (!learning::succeeded(s)) bad = s;
              }
            }
            check(bad, "predict_many");
            return Y;
          },
          py::arg("X"), py::arg("cutoff") = 0.001, "predict() of every row of X (rows × n_in), GIL released.")
      .def(
          "num_rfs",
          [](const Lwpr& l) {
            std::vector<int> n;
            for (int i = 0; i < l.n_out(); ++i) n.push_back(l.num_receptive_fields(i));
            return n;
          },
          "Receptive fields per output.")
      .def_property_readonly("n_data", &Lwpr::n_data, "accepted updates")
      .def_property_readonly("field_resets", &Lwpr::field_resets, "fields re-initialised after non-finite statistics")
      .def(
          "num_pruned",
          [](const Lwpr& l) {
            std::vector<std::int64_t> n;
            for (int i = 0; i < l.n_out(); ++i) n.push_back(l.num_pruned(i));
            return n;
          },
          "Fields removed by pruning so far, per output.")
      .def(
          "receptive_field",
          [](const Lwpr& l, int out, int k) {
            if (out < 0 || out >= l.n_out()) throw py::index_error(fmt::format("output {} out of range", out));
            if (k < 0 || k >= l.num_receptive_fields(out))
              throw py::index_error(fmt::format("receptive field {} out of range for output {}", k, out));
            const learning::ReceptiveFieldSummary f = l.receptive_field(out, k);
            py::dict d;
            d["center"] = f.center;
            d["metric"] = f.metric;
            d["slope"] = f.slope;
            d["offset"] = f.offset;
            d["mean_x"] = f.mean_x;
            d["projections"] = f.projections;
            d["n_data"] = f.n_data;
            d["trustworthy"] = f.trustworthy;
            return d;
          },
          py::arg("out"), py::arg("k"), "Field k of output `out` in input units: center, metric D, slope, offset, ...")
      .def(
          "save", [](const Lwpr& l, const std::string& path) { l.save(path); }, py::arg("path"),
          "Writes the model atomically: JSON for a .json path, else the versioned, checksummed binary format.")
      .def_static("load", &Lwpr::load, py::arg("path"), "Reads a model written by save (OSError naming the problem).")
      .def(
          "to_bytes", [](const Lwpr& l) { return to_bytes(l.to_binary()); }, "The binary format as bytes.")
      .def_static(
          "from_bytes", [](const py::bytes& b) { return Lwpr::from_binary(std::string(b), "<bytes>"); },
          py::arg("data"), "A model from to_bytes() (OSError for damaged data).")
      .def(py::pickle([](const Lwpr& l) { return to_bytes(l.to_binary()); },
                      [](const py::bytes& b) { return Lwpr::from_binary(std::string(b), "<pickle>"); }))
      .def("__copy__", [](const Lwpr& l) { return l; })
      .def("__deepcopy__", [](const Lwpr& l, py::dict) { return l; })
      .def("__repr__", [](const Lwpr& l) {
        std::string rfs;
        for (int i = 0; i < l.n_out(); ++i) rfs += fmt::format("{}{}", i ? ", " : "", l.num_receptive_fields(i));
        return fmt::format("<mcnn.learning.Lwpr {} -> {}, {} updates, receptive fields [{}]>", l.n_in(), l.n_out(),
                           l.n_data(), rfs);
      });
}

}  // namespace mcnn::python
