#pragma once
// Shared pieces of mcnn's Python extension module `mcnn._mcnn`: one bind_* function per C++ layer,
// the conversion of Python configurations (dicts, YAML files) to YAML documents, argument checks for
// numpy arrays, and numpy views of Eigen storage (no copy; read-only unless asked).

#include <Eigen/Core>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include <string>

namespace mcnn::python {

namespace py = pybind11;

void bind_io(py::module_& m);
void bind_learning(py::module_& m);
void bind_cerebellum(py::module_& m);
void bind_control(py::module_& m);
void bind_plants(py::module_& m);
void bind_experiments(py::module_& m);

/// A configuration given from Python: the YAML document, the name messages use ("<dict>" or the file)
/// and the folder relative file names in it start from (the file's, or the working directory).
struct ConfigSource {
  YAML::Node root;
  std::string where;
  std::string dir;
  std::string path;  ///< the file, when the source was one ("" for a dict)
};
/// A Mapping becomes a YAML document in memory; a str or os.PathLike names a YAML file (OSError if it
/// cannot be read, ValueError naming the line for a syntax error). Anything else: TypeError naming `what`.
ConfigSource config_source(py::handle source, const char* what);
/// A Python value as a YAML node: Mapping → map (str keys), list / tuple / numpy array → sequence,
/// bool, int, float (shortest exact form, NaN and ±inf as .nan / ±.inf), str, None → null.
/// TypeError naming `key` for anything else.
YAML::Node to_yaml(py::handle value, const std::string& key);
/// A YAML node as a Python value (maps → dict, sequences → list, scalars → int, float, bool or str).
py::object from_yaml(const YAML::Node& node);

/// A C-contiguous float64 array from any array-like (copied only if it is not one already); TypeError
/// naming `name` when it holds no numbers.
py::array_t<double, py::array::c_style | py::array::forcecast> as_doubles(py::handle value, const char* name);
/// A 1-D float64 array of exactly `n` entries (ValueError "NAME must have shape (n,), got (...)").
py::array_t<double, py::array::c_style | py::array::forcecast> vector_arg(py::handle value, Eigen::Index n,
                                                                          const char* name);
/// A (rows, cols) float64 array in column-major order, for Eigen::Map<const MatrixXd>.
py::array_t<double, py::array::f_style | py::array::forcecast> matrix_arg(py::handle value, Eigen::Index rows,
                                                                          Eigen::Index cols, const char* name);
inline Eigen::Map<const Eigen::VectorXd> map_vector(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  return {a.data(), static_cast<Eigen::Index>(a.size())};
}

/// A numpy view of Eigen storage owned by `owner` (kept alive by the view). Read-only unless `writable`.
py::array view(const Eigen::VectorXd& v, py::handle owner, bool writable = false);
py::array view(const Eigen::VectorXi& v, py::handle owner, bool writable = false);
py::array view(const Eigen::MatrixXd& m, py::handle owner, bool writable = false);

/// Python bytes ↔ std::string, without surprises for embedded zeros.
inline py::bytes to_bytes(const std::string& s) { return py::bytes(s.data(), s.size()); }

}  // namespace mcnn::python
