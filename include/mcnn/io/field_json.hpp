#pragma once
/// @file
/// The JSON object of a struct with a field table (field_table.hpp): numbers and booleans as they
/// are, enums by name, vectors as lists, matrices as lists of rows, number-list types (e.g. a range)
/// as their fixed list, nested field-table structs as objects. One writer for every configuration
/// that results files and checkpoints record, and a reader (`read_fields_json`) for settings that
/// arrive as a JSON object (a granular layer's `granular:` map).

#include "mcnn/io/field_table.hpp"

#include <Eigen/Core>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

namespace mcnn::io {

/// The object of the fields of `table` (a tuple of io::field of Owner) read from `o`.
template <class Owner, class Table>
nlohmann::json fields_json(const Owner& o, const Table& table) {
  nlohmann::json j = nlohmann::json::object();
  for_each_field(table, [&](const auto& f) {
    using T = typename std::decay_t<decltype(f)>::value_type;
    const T& v = f.of(o);
    const std::string key(f.name);
    if constexpr (std::is_enum_v<T>) {
      j[key] = std::string(enum_name(v));
    } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
      j[key] = std::vector<double>(v.data(), v.data() + v.size());
    } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
      nlohmann::json rows = nlohmann::json::array();
      for (Eigen::Index r = 0; r < v.rows(); ++r) {
        nlohmann::json row = nlohmann::json::array();
        for (Eigen::Index c = 0; c < v.cols(); ++c) row.push_back(v(r, c));
        rows.push_back(row);
      }
      j[key] = rows;
    } else if constexpr (has_number_list<T>::value) {
      nlohmann::json list = nlohmann::json::array();
      for (int i = 0; i < NumberList<T>::size; ++i) list.push_back(NumberList<T>::at(v, i));
      j[key] = list;
    } else if constexpr (has_field_table<T>::value) {
      j[key] = fields_json(v);
    } else {
      j[key] = v;
    }
  });
  return j;
}

/// The object of Owner's own field table.
template <class Owner>
nlohmann::json fields_json(const Owner& o) {
  return fields_json(o, Owner::fields());
}

/// Reads the members of `obj` that are fields of Owner's table into `o`, each checked against its
/// field's type, bounds and size as it is read: numbers (an int must be integral), booleans, enums by
/// name, vectors as a list of `size(o)` numbers or one number for every entry. Keys that are not
/// fields are left for the caller. A bad value calls `fail(key, problem, value)`, which must not
/// return (it throws with the caller's context), e.g. fail("solver", "must be cholesky or covariance",
/// "qr"). Fields of other types cannot be read this way (a compile-time error).
template <class Owner, class Fail>
void read_fields_json(const nlohmann::json& obj, Owner& o, Fail&& fail) {
  for_each_field(Owner::fields(), [&](const auto& f) {
    using T = typename std::decay_t<decltype(f)>::value_type;
    const std::string key(f.name);
    if (!obj.is_object() || !obj.contains(key)) return;
    const nlohmann::json& v = obj[key];
    const auto number = [&](const nlohmann::json& x) {
      const bool bounded = std::isfinite(f.bounds.lo) || std::isfinite(f.bounds.hi);
      if (!x.is_number() || !f.bounds.contains(x.get<double>()))
        fail(key, bounded ? "must be " + f.bounds.describe() : std::string("must be a finite number"), v);
      return x.get<double>();
    };
    if constexpr (std::is_same_v<T, double>) {
      f.of(o) = number(v);
    } else if constexpr (std::is_same_v<T, int>) {
      const double x = number(v);
      if (std::floor(x) != x || std::abs(x) > 2147483647.0) fail(key, "must be an integer", v);
      f.of(o) = static_cast<int>(x);
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!v.is_boolean()) fail(key, "must be true or false", v);
      f.of(o) = v.get<bool>();
    } else if constexpr (std::is_enum_v<T>) {
      if (!v.is_string() || !enum_from_name(v.get<std::string>(), f.of(o)))
        fail(key, "must be " + enum_choices<T>(), v);
    } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
      const int n = f.size(o);
      Eigen::VectorXd x(n);
      if (v.is_array()) {
        if (static_cast<int>(v.size()) != n) fail(key, fmt::format("must have {} entries", n), v);
        for (int j = 0; j < n; ++j) x[j] = number(v[static_cast<std::size_t>(j)]);
      } else {
        x.setConstant(number(v));
      }
      f.of(o) = x;
    } else {
      static_assert(sizeof(T) == 0, "read_fields_json: no JSON reading for this field type");
    }
  });
}

}  // namespace mcnn::io
