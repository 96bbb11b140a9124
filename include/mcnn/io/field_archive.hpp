#pragma once
/// @file
/// The binary and JSON formats of a struct with a field table: `describe_fields(archive, owner)`
/// visits the fields in declaration order with an archive (the interface of the model and circuit
/// file formats: scalar(key, T&), vector(key, VectorXd&, size), matrix(key, MatrixXd&, rows, cols),
/// push/pop). Enums are stored by name. When reading, numbers outside a field's bounds and unknown
/// enum names raise `Error` (the archive's format error) naming the field.

#include "mcnn/io/field_table.hpp"

#include <limits>
#include <string>
#include <type_traits>

namespace mcnn::io {

/// Visits every field of `o` with the archive `a` (reads into `o` when `A::reading`). `Error` is the
/// exception type thrown for a value out of bounds while reading. `format_version` is the version of
/// the file read or written: fields first stored by a later version (Field::since) are skipped and
/// keep their value; the default visits every field (the newest format).
template <class Error, class A, class Owner>
void describe_fields(A& a, Owner& o, int format_version = std::numeric_limits<int>::max()) {
  for_each_field(Owner::fields(), [&](const auto& f) {
    using T = typename std::decay_t<decltype(f)>::value_type;
    if (f.since_version > format_version) return;
    const std::string key(f.name);
    T& v = f.of(o);
    if constexpr (std::is_enum_v<T>) {
      std::string name(enum_name(v));
      a.scalar(key.c_str(), name);
      if constexpr (A::reading) {
        if (!enum_from_name(name, v))
          throw Error(fmt::format("{}: expected {} (got '{}')", key, enum_choices<T>(), name));
      }
    } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
      a.vector(key.c_str(), v, f.size(o));
    } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
      a.matrix(key.c_str(), v, f.size(o), f.size(o));
    } else {
      a.scalar(key.c_str(), v);
      if constexpr (A::reading && (std::is_same_v<T, int> || std::is_same_v<T, double>)) {
        if (!f.bounds.contains(static_cast<double>(v)))
          throw Error(fmt::format("{}: must be {} (got {})", key, f.bounds.describe(), v));
      }
    }
  });
}

}  // namespace mcnn::io
