#pragma once
/// @file
/// YAML reading driven by a field table: `read_fields(reader, node, prefix, owner)` reads a map whose
/// keys are the owner's field names. Every value is checked against its field's type, size and bounds
/// as it is read, and errors name the file, the line and the full key ("FILE:LINE: key 'lwpr.w_gen':
/// must be in (0, 1) (got 1.5)"). A key that is not a field is an error; it cannot fall into another
/// field, because the key is looked up in the table, not in a chain of comparisons.

#include "mcnn/io/field_table.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

namespace mcnn::io {

template <class Owner>
void read_fields(const YamlReader& rd, const YAML::Node& node, const std::string& prefix, Owner& o,
                 const std::set<std::string>& extra = {}, const std::set<std::string>& implied = {});

template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {};
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};

/// Reads one value of type T at `node` (`key` names it in messages). Numbers are checked against
/// `bounds`; vectors have `size` entries (one number is broadcast); square matrices are size × size
/// (one number means `scalar_means`, and for ScalarMeans::identity a list of numbers is the diagonal).
template <class T>
T read_value(const YamlReader& rd, const YAML::Node& node, const std::string& key, const Bounds& bounds = {},
             int size = 0, ScalarMeans scalar_means = ScalarMeans::constant) {
  const auto check = [&](const YAML::Node& at, double v) {
    if (!bounds.contains(v)) rd.fail(at, key, "must be " + bounds.describe());
  };
  if constexpr (std::is_same_v<T, double>) {
    const double v = rd.number(node, key);
    check(node, v);
    return v;
  } else if constexpr (std::is_same_v<T, int>) {
    const int v = rd.integer(node, key);
    check(node, v);
    return v;
  } else if constexpr (std::is_same_v<T, bool>) {
    return rd.boolean(node, key);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return rd.scalar<std::string>(node, key, "a string");
  } else if constexpr (std::is_enum_v<T>) {
    const std::string choices = enum_choices<T>();
    const std::string name = rd.scalar<std::string>(node, key, choices.c_str());
    T v{};
    if (!enum_from_name(name, v)) rd.fail(node, key, "expected " + choices);
    return v;
  } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
    Eigen::VectorXd v = rd.vector(node, key, size);
    for (Eigen::Index j = 0; j < v.size(); ++j)
      check(node.IsSequence() ? node[static_cast<std::size_t>(j)] : node, v[j]);
    return v;
  } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
    Eigen::MatrixXd m;
    if (node.IsScalar()) {
      const double x = rd.number(node, key);
      m = scalar_means == ScalarMeans::identity ? Eigen::MatrixXd(x * Eigen::MatrixXd::Identity(size, size))
                                                : Eigen::MatrixXd::Constant(size, size, x);
    } else if (scalar_means == ScalarMeans::identity && node.IsSequence() && node.size() > 0 && node[0].IsScalar()) {
      m = rd.vector(node, key, size).asDiagonal();
    } else {
      m = rd.matrix(node, key, size);
    }
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      if (!bounds.contains(m.data()[i])) rd.fail(node, key, "entries must be " + bounds.describe());
    }
    return m;
  } else if constexpr (is_vector<T>::value) {  // a list of names, or of maps of a struct with a table
    if (!node.IsSequence()) rd.fail(node, key, "expected a list");
    T list;
    for (const auto& item : node) list.push_back(read_value<typename T::value_type>(rd, item, key, bounds));
    return list;
  } else if constexpr (is_optional<T>::value) {
    return T(read_value<typename T::value_type>(rd, node, key, bounds));
  } else if constexpr (has_field_table<T>::value) {
    T v{};
    read_fields(rd, node, key + ".", v);
    return v;
  } else if constexpr (has_number_list<T>::value) {
    using L = NumberList<T>;
    if (!node.IsSequence() || static_cast<int>(node.size()) != L::size || !node[0].IsScalar()) {
      rd.fail(node, key, fmt::format("expected a list of {} numbers", L::size));
    }
    T v{};
    for (int i = 0; i < L::size; ++i) L::at(v, i) = rd.number(node[static_cast<std::size_t>(i)], key);
    if (const char* problem = L::problem(v)) rd.fail(node, key, problem);
    return v;
  } else {
    static_assert(sizeof(T) == 0, "read_value: no YAML reading for this type");
  }
}

/// Whether `node` holds one value of type T (as opposed to a list of them): used to tell a value
/// broadcast to every joint from a per-joint list.
template <class T>
bool is_single_value(const YAML::Node& node) {
  if constexpr (has_number_list<T>::value) {
    return node.IsSequence() && static_cast<int>(node.size()) == NumberList<T>::size && node[0].IsScalar();
  } else {
    return node.IsScalar();
  }
}

/// Reads the map `node` into `o`: every key must be a field of Owner's table (or one of `extra`,
/// which is skipped for the caller). Nested structs with their own table are read from nested maps.
/// `prefix` ("lwpr." or "") is prepended to keys in messages. Fields named in `implied` are set by
/// the context (e.g. an LWPR's dimensions by its circuit) and may not be given.
template <class Owner>
void read_fields(const YamlReader& rd, const YAML::Node& node, const std::string& prefix, Owner& o,
                 const std::set<std::string>& extra, const std::set<std::string>& implied) {
  if (!node.IsMap())
    rd.fail(node, prefix.empty() ? "(top level)" : prefix.substr(0, prefix.size() - 1), "expected a map");
  for (const auto& kv : node) {
    const std::string name = kv.first.as<std::string>();
    const std::string key = prefix + name;
    if (implied.count(name) != 0) rd.fail(kv.first, key, "is implied here and cannot be set");
    bool found = false;
    for_each_field(Owner::fields(), [&](const auto& f) {
      using T = typename std::decay_t<decltype(f)>::value_type;
      if (found || f.name != name) return;
      found = true;
      if constexpr (has_field_table<T>::value) {
        read_fields(rd, kv.second, key + ".", f.of(o));  // into the existing value: its defaults stay
      } else {
        f.of(o) = read_value<T>(rd, kv.second, key, f.bounds, f.size ? f.size(o) : 0, f.scalar_means);
      }
    });
    if (!found && extra.count(name) == 0) {
      std::string names;
      for (const std::string_view n : field_names<Owner>()) {
        if (implied.count(std::string(n)) == 0) names += (names.empty() ? "" : ", ") + std::string(n);
      }
      for (const std::string& n : extra) names += ", " + n;
      rd.fail(kv.first, key, "unknown key (expected one of: " + names + ")");
    }
  }
}

}  // namespace mcnn::io
