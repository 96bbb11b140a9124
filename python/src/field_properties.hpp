#pragma once
// Python attributes generated from a field table (mcnn/io/field_table.hpp): one property per field,
// named as in the table and in files, documented with the field's doc, unit and bounds, checked on
// assignment with the table's bounds (ValueError naming the field, the bounds and the value).

#include "bindings.hpp"

#include "mcnn/io/field_table.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace mcnn::python {

/// "doc [unit] (bounds)" for the property's docstring.
template <class F>
std::string field_doc(const F& f) {
  using T = typename F::value_type;
  std::string d(f.doc);
  if (!f.unit.empty()) d += fmt::format(" [{}]", f.unit);
  if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int> || std::is_same_v<T, Eigen::VectorXd> ||
                std::is_same_v<T, Eigen::MatrixXd>) {
    d += fmt::format(" ({})", f.bounds.describe());
  }
  if constexpr (io::has_enum_names<T>::value) d += " (" + io::enum_choices<T>() + ")";
  return d;
}

/// A number for field `name`: a Python int or float (not a bool, not a str), finite and in bounds.
inline double number_arg(py::handle v, std::string_view name, const io::Bounds& b) {
  if (py::isinstance<py::bool_>(v) ||
      !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")))
    throw py::type_error(fmt::format("{} must be a number (got {})", name, py::repr(v).cast<std::string>()));
  const double x = v.cast<double>();
  if (!b.contains(x)) throw py::value_error(fmt::format("{} must be {} (got {})", name, b.describe(), x));
  return x;
}

/// Sets a vector field from a number (every entry) or n numbers, each in bounds.
inline Eigen::VectorXd vector_value(py::handle v, Eigen::Index n, std::string_view name, const io::Bounds& b) {
  Eigen::VectorXd out(n);
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) {
    out.setConstant(number_arg(v, name, b));
    return out;
  }
  const std::string key(name);
  const auto a = vector_arg(v, n, key.c_str());
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!b.contains(a.data()[j]))
      throw py::value_error(fmt::format("{}[{}] must be {} (got {})", name, j, b.describe(), a.data()[j]));
    out[j] = a.data()[j];
  }
  return out;
}

/// Sets an n × n matrix field from a number (d·I or every entry, as the field says), n numbers (a
/// diagonal, for identity-like fields) or an n × n array; entries in bounds.
inline Eigen::MatrixXd matrix_value(py::handle v, Eigen::Index n, std::string_view name, const io::Bounds& b,
                                    io::ScalarMeans scalar_means) {
  const bool identity = scalar_means == io::ScalarMeans::identity;
  Eigen::MatrixXd out;
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) {
    const double x = number_arg(v, name, io::any_finite);
    out = identity ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n) * x) : Eigen::MatrixXd::Constant(n, n, x);
  } else {
    const std::string key(name);
    const auto a = as_doubles(v, key.c_str());
    if (identity && a.ndim() == 1 && a.shape(0) == n) {
      out = Eigen::Map<const Eigen::VectorXd>(a.data(), n).asDiagonal();
    } else {
      const auto m = matrix_arg(v, n, n, key.c_str());
      out = Eigen::Map<const Eigen::MatrixXd>(m.data(), n, n);
    }
  }
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    if (!b.contains(out.data()[i]) && !(identity && out.data()[i] == 0.0))
      throw py::value_error(fmt::format("{}: entries must be {} (got {})", name, b.describe(), out.data()[i]));
  }
  return out;
}

/// Adds a property per field of Owner::fields() to `cls` (a py::class_<Owner>), and `_fields`, the
/// tuple of their names. Fields named in `read_only` get no setter (e.g. dimensions fixed at construction).
template <class Owner, class Class>
void def_fields(Class& cls, std::initializer_list<std::string_view> read_only = {}) {
  std::vector<std::string> names;
  io::for_each_field(Owner::fields(), [&](const auto& f) {
    using F = std::decay_t<decltype(f)>;
    using T = typename F::value_type;
    const std::string name(f.name);
    const std::string doc = field_doc(f);
    const bool writable = std::find(read_only.begin(), read_only.end(), f.name) == read_only.end();
    names.push_back(name);
    const auto define = [&](auto get, auto set) {
      if (writable)
        cls.def_property(name.c_str(), get, set, doc.c_str());
      else
        cls.def_property_readonly(name.c_str(), get, doc.c_str());
    };
    if constexpr (std::is_same_v<T, double>) {
      define([f](const Owner& o) { return f.of(o); },
             [f](Owner& o, py::handle v) { f.of(o) = number_arg(v, f.name, f.bounds); });
    } else if constexpr (std::is_same_v<T, int>) {
      define([f](const Owner& o) { return f.of(o); },
             [f](Owner& o, py::handle v) {
               if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v))
                 throw py::type_error(
                     fmt::format("{} must be an integer (got {})", f.name, py::repr(v).cast<std::string>()));
               f.of(o) = static_cast<int>(number_arg(v, f.name, f.bounds));
             });
    } else if constexpr (std::is_same_v<T, bool>) {
      define([f](const Owner& o) { return f.of(o); },
             [f](Owner& o, py::handle v) {
               if (!py::isinstance<py::bool_>(v))
                 throw py::type_error(
                     fmt::format("{} must be True or False (got {})", f.name, py::repr(v).cast<std::string>()));
               f.of(o) = v.cast<bool>();
             });
    } else if constexpr (std::is_same_v<T, std::string>) {
      define([f](const Owner& o) { return f.of(o); }, [f](Owner& o, const std::string& v) { f.of(o) = v; });
    } else if constexpr (io::has_enum_names<T>::value) {
      define([f](const Owner& o) { return std::string(io::enum_name(f.of(o))); },
             [f](Owner& o, const std::string& v) {
               T value{};
               if (!io::enum_from_name(v, value))
                 throw py::value_error(fmt::format("{} must be {} (got '{}')", f.name, io::enum_choices<T>(), v));
               f.of(o) = value;
             });
    } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
      define([f](const Owner& o) { return Eigen::VectorXd(f.of(o)); },
             [f](Owner& o, py::handle v) { f.of(o) = vector_value(v, f.size(o), f.name, f.bounds); });
    } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
      define([f](const Owner& o) { return Eigen::MatrixXd(f.of(o)); },
             [f](Owner& o, py::handle v) { f.of(o) = matrix_value(v, f.size(o), f.name, f.bounds, f.scalar_means); });
    } else if constexpr (io::has_number_list<T>::value) {
      using L = io::NumberList<T>;
      define(
          [f](const Owner& o) {
            py::tuple t(L::size);
            for (int i = 0; i < L::size; ++i) t[static_cast<std::size_t>(i)] = L::at(f.of(o), i);
            return t;
          },
          [f](Owner& o, py::handle v) {
            const auto a = vector_arg(v, L::size, std::string(f.name).c_str());
            T value = f.of(o);
            for (int i = 0; i < L::size; ++i) L::at(value, i) = a.data()[i];
            if (const char* problem = L::problem(value)) throw py::value_error(fmt::format("{}: {}", f.name, problem));
            f.of(o) = value;
          });
    } else if constexpr (io::has_field_table<T>::value) {
      if (writable)
        cls.def_property(
            name.c_str(), [f](Owner& o) -> T& { return f.of(o); }, [f](Owner& o, const T& v) { f.of(o) = v; },
            py::return_value_policy::reference_internal, doc.c_str());
    }
  });
  py::tuple t(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) t[i] = names[i];
  cls.attr("_fields") = t;
}

}  // namespace mcnn::python
