// Conversions shared by the bindings (bindings.hpp) and the module's exception translation.
#include "bindings.hpp"

#include "mcnn/io/yaml_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace mcnn::python {

namespace {

std::string type_name(py::handle value) { return py::str(py::type::of(value).attr("__name__")).cast<std::string>(); }

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += fmt::format("{}{}", i ? ", " : "", a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

py::handle config_error_type;  // mcnn.ConfigError (a ValueError), created in bind_io

}  // namespace

YAML::Node to_yaml(py::handle value, const std::string& key) {
  const std::string at = key.empty() ? "the configuration" : "key '" + key + "'";
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(value)) return YAML::Node(py::str(value).cast<std::string>());
  if (py::isinstance<py::float_>(value)) {
    const double v = value.cast<double>();
    if (std::isnan(v)) return YAML::Node(".nan");
    if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
    return YAML::Node(fmt::format("{}", v));  // shortest form that reads back exactly
  }
  if (py::isinstance<py::str>(value)) {
    YAML::Node n(value.cast<std::string>());
    return n;
  }
  const py::module_ collections = py::module_::import("collections.abc");
  if (py::isinstance(value, collections.attr("Mapping"))) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto item : py::reinterpret_borrow<py::object>(value).attr("items")()) {
      const py::tuple kv = item.cast<py::tuple>();
      if (!py::isinstance<py::str>(kv[0]))
        throw py::type_error(fmt::format("{}: keys must be strings (got {} of type {})", at,
                                         py::repr(kv[0]).cast<std::string>(), type_name(kv[0])));
      const std::string k = kv[0].cast<std::string>();
      map[k] = to_yaml(kv[1], key.empty() ? k : key + "." + k);
    }
    return map;
  }
  if (py::isinstance<py::array>(value) || py::hasattr(value, "tolist")) {  // numpy arrays and scalars
    return to_yaml(value.attr("tolist")(), key);
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const auto item : value) seq.push_back(to_yaml(item, fmt::format("{}[{}]", key, i++)));
    return seq;
  }
  throw py::type_error(
      fmt::format("{}: a value of type {} has no form in a configuration (use numbers, strings, lists or dicts)", at,
                  type_name(value)));
}

py::object from_yaml(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& kv : node) d[py::str(kv.first.as<std::string>())] = from_yaml(kv.second);
      return d;
    }
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const auto& item : node) l.append(from_yaml(item));
      return l;
    }
    case YAML::NodeType::Scalar: {
      const std::string s = node.Scalar();
      if (node.Tag() != "!") {  // unquoted: a number or a bool if it reads as one
        long long i;
        unsigned long long u;  // seeds reach 2^64 - 1
        double d;
        bool b;
        if (YAML::convert<long long>::decode(node, i)) return py::int_(i);
        if (s.find_first_of(".eE") == std::string::npos && YAML::convert<unsigned long long>::decode(node, u))
          return py::int_(u);
        if (YAML::convert<double>::decode(node, d)) return py::float_(d);
        if (YAML::convert<bool>::decode(node, b)) return py::bool_(b);
      }
      return py::str(s);
    }
    default:
      return py::none();
  }
}

ConfigSource config_source(py::handle source, const char* what) {
  ConfigSource c;
  const py::module_ os = py::module_::import("os");
  if (py::isinstance<py::str>(source) || py::isinstance(source, os.attr("PathLike"))) {
    c.path = py::str(os.attr("fspath")(source)).cast<std::string>();
    c.where = c.path;
    c.dir = std::filesystem::path(c.path).parent_path().string();
    c.root = io::load_config_file(c.path);
    return c;
  }
  if (!py::isinstance(source, py::module_::import("collections.abc").attr("Mapping")))
    throw py::type_error(
        fmt::format("{} must be a dict or the path of a YAML file (got a {})", what, type_name(source)));
  c.where = "<dict>";
  c.dir = std::filesystem::current_path().string();
  c.root = to_yaml(source, "");
  return c;
}

py::array_t<double, py::array::c_style | py::array::forcecast> as_doubles(py::handle value, const char* name) {
  if (value.is_none() || py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value))
    throw py::type_error(fmt::format("{} must be an array of numbers (got {})", name, type_name(value)));
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) throw py::type_error(fmt::format("{} must be an array of numbers (got {})", name, type_name(value)));
  return a;
}

py::array_t<double, py::array::c_style | py::array::forcecast> vector_arg(py::handle value, Eigen::Index n,
                                                                          const char* name) {
  auto a = as_doubles(value, name);
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(fmt::format("{} must have shape ({},), got {}", name, n, shape_of(a)));
  return a;
}

py::array_t<double, py::array::f_style | py::array::forcecast> matrix_arg(py::handle value, Eigen::Index rows,
                                                                          Eigen::Index cols, const char* name) {
  if (value.is_none() || py::isinstance<py::str>(value))
    throw py::type_error(fmt::format("{} must be an array of numbers (got {})", name, type_name(value)));
  auto a = py::array_t<double, py::array::f_style | py::array::forcecast>::ensure(value);
  if (!a) throw py::type_error(fmt::format("{} must be an array of numbers (got {})", name, type_name(value)));
  if (a.ndim() != 2 || a.shape(0) != rows || a.shape(1) != cols)
    throw py::value_error(fmt::format("{} must have shape ({}, {}), got {}", name, rows, cols, shape_of(a)));
  return a;
}

namespace {
template <class Scalar>
py::array make_view(const Scalar* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                    py::handle owner, bool writable) {
  py::array a(py::dtype::of<Scalar>(), std::move(shape), std::move(strides), data, owner);
  if (!writable) py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
}  // namespace

py::array view(const Eigen::VectorXd& v, py::handle owner, bool writable) {
  return make_view(v.data(), {v.size()}, {sizeof(double)}, owner, writable);
}
py::array view(const Eigen::VectorXi& v, py::handle owner, bool writable) {
  return make_view(v.data(), {v.size()}, {sizeof(int)}, owner, writable);
}
py::array view(const Eigen::MatrixXd& m, py::handle owner, bool writable) {
  return make_view(m.data(), {m.rows(), m.cols()},
                   {static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double) * m.rows())},
                   owner, writable);
}

void bind_io(py::module_& m) {
  // mcnn.ConfigError: a ValueError with .file, .line, .key and .problem of the C++ io::ConfigError.
  config_error_type = py::exception<io::ConfigError>(m, "ConfigError", PyExc_ValueError).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::ConfigError& e) {
      py::object err = py::reinterpret_borrow<py::object>(config_error_type)(e.what());
      err.attr("file") = e.file;
      err.attr("line") = e.line;
      err.attr("key") = e.key;
      err.attr("problem") = e.message;
      PyErr_SetObject(config_error_type.ptr(), err.ptr());
    } catch (const py::builtin_exception&) {
      throw;  // py::value_error etc. (they derive from std::runtime_error): pybind11 maps them
    } catch (const std::range_error&) {
      throw;  // pybind11's own mapping (ValueError)
    } catch (const std::overflow_error&) {
      throw;
    } catch (const std::runtime_error& e) {
      // In mcnn a runtime_error is always about a file or a saved state: unreadable, truncated, corrupt.
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::logic_error& e) {
      if (dynamic_cast<const std::invalid_argument*>(&e) || dynamic_cast<const std::out_of_range*>(&e) ||
          dynamic_cast<const std::length_error*>(&e) || dynamic_cast<const std::domain_error*>(&e))
        throw;
      PyErr_SetString(PyExc_NotImplementedError, e.what());  // e.g. a plant that cannot save its state
    }
  });
}

}  // namespace mcnn::python
