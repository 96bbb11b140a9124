#include "mcnn/io/yaml_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

namespace mcnn::io {

void YamlReader::fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
  const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  std::string got;
  try {
    got = YAML::Dump(node);
  } catch (...) {
    got = "?";
  }
  // Nodes built in memory (e.g. from a Python dict) have no line: "WHERE: key ...".
  const std::string place = line > 0 ? fmt::format("{}:{}", where_, line) : where_;
  const std::string at = key.empty() ? "" : fmt::format(" key '{}':", key);
  throw ConfigError(where_, line, key, problem, fmt::format("{}:{} {} (got {})", place, at, problem, got));
}

void YamlReader::for_each_key(const YAML::Node& node, const std::string& where, const std::set<std::string>& allowed,
                              const std::function<void(const std::string&, const YAML::Node&)>& f) const {
  if (!node.IsMap()) fail(node, where, "expected a map");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string full = where.empty() ? key : where + "." + key;
    if (allowed.count(key) == 0) {
      fail(kv.first, full, fmt::format("unknown key (expected one of: {})", fmt::join(allowed, ", ")));
    }
    f(key, kv.second);
  }
}

Eigen::VectorXd YamlReader::vector(const YAML::Node& node, const std::string& key, int size) const {
  if (node.IsScalar()) return Eigen::VectorXd::Constant(size, number(node, key));
  if (!node.IsSequence() || static_cast<int>(node.size()) != size) {
    fail(node, key, fmt::format("expected a number or a list of {} numbers", size));
  }
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = number(node[static_cast<std::size_t>(i)], key);
  return v;
}

Eigen::MatrixXd YamlReader::matrix(const YAML::Node& node, const std::string& key, int n) const {
  if (!node.IsSequence() || static_cast<int>(node.size()) != n) fail(node, key, fmt::format("expected {} rows", n));
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i) {
    const YAML::Node row = node[static_cast<std::size_t>(i)];
    if (!row.IsSequence() || static_cast<int>(row.size()) != n) {
      fail(row, key, fmt::format("row {} must be a list of {} numbers", i + 1, n));
    }
    for (int j = 0; j < n; ++j) m(i, j) = number(row[static_cast<std::size_t>(j)], key);
  }
  return m;
}

}  // namespace mcnn::io
