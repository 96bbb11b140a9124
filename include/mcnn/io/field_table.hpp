#pragma once
/// @file
/// Field tables: every parameter and state struct declares its members once — name, doc, unit,
/// bounds or allowed values — as a `static constexpr auto fields()` returning a tuple of `Field`s.
/// The default of a field is the value a default-built owner has (its member initialiser or its
/// `make`/`defaults` factory). Visitors over the table give the YAML reading (field_yaml.hpp),
/// the validation (`check_bounds` below), the JSON and binary formats (field_archive.hpp) and the
/// names of CSV columns, so that a new member is one line in one place.

#include <Eigen/Core>
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace mcnn::io {

/// The interval a number (or every entry of a vector or matrix) must lie in; NaN and ±∞ are
/// always refused. `lo_open` / `hi_open` exclude the end point.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  /// v is finite and inside the interval.
  constexpr bool contains(double v) const {
    if (!(v == v) || v == std::numeric_limits<double>::infinity() || v == -std::numeric_limits<double>::infinity())
      return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  /// "finite and >= 0", "finite and > 0", "in (0, 1]", "finite".
  std::string describe() const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi) return fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
    if (has_lo) return fmt::format("finite and {} {}", lo_open ? ">" : ">=", lo);
    if (has_hi) return fmt::format("finite and {} {}", hi_open ? "<" : "<=", hi);
    return "finite";
  }
};

/// Common bounds.
inline constexpr Bounds any_finite{};
inline constexpr Bounds non_negative{0.0};
inline constexpr Bounds positive{0.0, std::numeric_limits<double>::infinity(), true};
inline constexpr Bounds at_least_one{1.0};

/// The named values of an enum used in files: specialise with
/// `static constexpr std::array<std::pair<std::string_view, E>, K> values`.
template <class E>
struct EnumNames;

template <class T, class = void>
struct has_enum_names : std::false_type {};
template <class T>
struct has_enum_names<T, std::void_t<decltype(EnumNames<T>::values)>> : std::true_type {};

/// The file name of an enum value ("?" for a value without a name).
template <class E>
std::string_view enum_name(E value) {
  for (const auto& [name, v] : EnumNames<E>::values) {
    if (v == value) return name;
  }
  return "?";
}
/// The enum value named `name`, or false.
template <class E>
bool enum_from_name(std::string_view name, E& value) {
  for (const auto& [n, v] : EnumNames<E>::values) {
    if (n == name) {
      value = v;
      return true;
    }
  }
  return false;
}
/// "a, b or c".
template <class E>
std::string enum_choices() {
  std::string out;
  const std::size_t k = EnumNames<E>::values.size();
  for (std::size_t i = 0; i < k; ++i) {
    out += (i == 0 ? "" : (i + 1 == k ? " or " : ", ")) + std::string(EnumNames<E>::values[i].first);
  }
  return out;
}

/// A small value type stored in files as a fixed list of numbers (e.g. a range [lo, hi]): specialise
/// with `static constexpr int size`, `static double& at(T&, int)`, `static double at(const T&, int)`
/// and `static const char* problem(const T&)` (nullptr when the value is valid, else why not).
template <class T>
struct NumberList;

template <class T, class = void>
struct has_number_list : std::false_type {};
template <class T>
struct has_number_list<T, std::void_t<decltype(NumberList<T>::size)>> : std::true_type {};

/// What a single number given for a square matrix field means.
enum class ScalarMeans {
  constant,  ///< every entry equals it
  identity,  ///< it times the identity (a list of numbers then means a diagonal)
};

/// One declared member of `Owner`, of type `T` (double, int, bool, an enum with `EnumNames`,
/// Eigen::VectorXd, Eigen::MatrixXd, or a struct with its own field table).
/// Vectors have `size(owner)` entries; matrices are size × size.
template <class Owner, class T>
struct Field {
  using owner_type = Owner;
  using value_type = T;
  std::string_view name;
  std::string_view doc;
  std::string_view unit;
  T Owner::*member;
  Bounds bounds{};
  int (*size)(const Owner&) = nullptr;
  ScalarMeans scalar_means = ScalarMeans::constant;
  /// The first version of the owner's binary format that stores this field (0: every version); an
  /// older file lacks it, and reading one keeps the owner's value (its default).
  int since_version = 0;

  constexpr T& of(Owner& o) const { return o.*member; }
  constexpr const T& of(const Owner& o) const { return o.*member; }
  /// This field, first stored by format version `version` (see since_version).
  constexpr Field since(int version) const {
    Field f = *this;
    f.since_version = version;
    return f;
  }
};

/// Builds a field; `make_field<&S::x>(...)` is not possible for data members before C++26, so the
/// member pointer is an argument.
template <class Owner, class T>
constexpr Field<Owner, T> field(std::string_view name, T Owner::*member, std::string_view doc,
                                std::string_view unit = "", Bounds bounds = {}) {
  return Field<Owner, T>{name, doc, unit, member, bounds};
}
/// A vector or square-matrix field whose size depends on the owner.
template <class Owner, class T>
constexpr Field<Owner, T> sized_field(std::string_view name, T Owner::*member, int (*size)(const Owner&),
                                      std::string_view doc, std::string_view unit = "", Bounds bounds = {},
                                      ScalarMeans scalar_means = ScalarMeans::constant) {
  return Field<Owner, T>{name, doc, unit, member, bounds, size, scalar_means};
}

/// Calls `f(field)` for every field of the table, in declaration order.
template <class Table, class F>
constexpr void for_each_field(const Table& table, F&& f) {
  std::apply([&](const auto&... fs) { (f(fs), ...); }, table);
}

template <class T, class = void>
struct has_field_table : std::false_type {};
template <class T>
struct has_field_table<T, std::void_t<decltype(T::fields())>> : std::true_type {};

/// The names of the table's fields, in order.
template <class T>
std::vector<std::string_view> field_names() {
  std::vector<std::string_view> out;
  for_each_field(T::fields(), [&](const auto& f) { out.push_back(f.name); });
  return out;
}

/// Throws std::invalid_argument "PREFIX NAME must be BOUNDS (got V)" for the first number field
/// (double or int, or an entry of a vector or matrix field) outside its bounds, and "NAME: expected
/// K entries, got M" for a vector or matrix of the wrong size. `prefix` may be empty; `suffix`
/// (e.g. "[joint 2]") follows the name.
template <class Owner>
void check_bounds(const Owner& o, const std::string& prefix, const std::string& suffix = "") {
  const auto fail = [&](std::string_view name, const std::string& problem) {
    throw std::invalid_argument(fmt::format("{}{}{}{}{}", prefix, name, suffix, problem[0] == ':' ? "" : " ", problem));
  };
  for_each_field(Owner::fields(), [&](const auto& f) {
    using T = typename std::decay_t<decltype(f)>::value_type;
    const T& v = f.of(o);
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>) {
      if (!f.bounds.contains(static_cast<double>(v)))
        fail(f.name, fmt::format("must be {} (got {})", f.bounds.describe(), v));
    } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
      const int n = f.size(o);
      if (v.size() != n) fail(f.name, fmt::format(": expected {} entries, got {}", n, v.size()));
      for (Eigen::Index j = 0; j < v.size(); ++j) {
        if (!f.bounds.contains(v[j]))
          throw std::invalid_argument(
              fmt::format("{}{}[{}]{} must be {} (got {})", prefix, f.name, j + 1, suffix, f.bounds.describe(), v[j]));
      }
    } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
      const int n = f.size(o);
      if (v.rows() != n || v.cols() != n)
        fail(f.name, fmt::format(": expected a {}x{} matrix, got {}x{}", n, n, v.rows(), v.cols()));
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        if (!f.bounds.contains(v.data()[i])) fail(f.name, fmt::format(": entries must be {}", f.bounds.describe()));
      }
    }
  });
}

}  // namespace mcnn::io
