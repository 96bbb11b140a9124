#pragma once
/// @file
/// The JSON object of a struct with a field table (field_table.hpp): numbers and booleans as they
/// are, enums by name, vectors as lists, matrices as lists of rows, number-list types (e.g. a range)
/// as their fixed list, nested field-table structs as objects. One writer for every configuration
/// that results files and checkpoints record.

#include "mcnn/io/field_table.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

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

}  // namespace mcnn::io
