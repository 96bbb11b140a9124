#pragma once
/// @file
/// Typed reading of YAML values with errors that name the file, the line, the key and the value:
/// "FILE:LINE: key 'K': expected a number (got fast)". Used by every configuration reader.

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <initializer_list>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace mcnn::io {

/// A configuration error at a place in a file: what() is "FILE:LINE: key 'KEY': MESSAGE (got VALUE)".
/// Derives from std::invalid_argument, so callers that only report messages need not know it.
struct ConfigError : std::invalid_argument {
  ConfigError(std::string in_file, int at_line, std::string at_key, std::string problem, const std::string& what)
      : std::invalid_argument(what),
        file(std::move(in_file)),
        line(at_line),
        key(std::move(at_key)),
        message(std::move(problem)) {}
  std::string file;     ///< the file (or other source) the value came from
  int line;             ///< 1-based line, 0 when unknown
  std::string key;      ///< the full key, e.g. "controller.inverse.lwpr.w_gen"
  std::string message;  ///< the problem, e.g. "must be in (0, 1)"
};

/// Configuration files are limited to this size.
inline constexpr std::size_t kMaxConfigBytes = 16u << 20;  // 16 MiB

/// The text of a configuration file: std::runtime_error "PATH: cannot open: REASON" when it cannot be
/// read; std::invalid_argument naming the file when it is not a regular file (a directory, device,
/// FIFO), larger than kMaxConfigBytes, or not text (a NUL byte, with its offset).
std::string read_config_text(const std::string& path);

/// One YAML document parsed strictly; `where` names it in messages. ConfigError "WHERE:LINE: ..." for
/// a syntax error, a second document (---), or a key that appears twice in one map (yaml-cpp would
/// keep one of them silently). An empty text is a null node.
YAML::Node parse_config(const std::string& text, const std::string& where);

/// read_config_text + parse_config.
YAML::Node load_config_file(const std::string& path);

/// Reads values from nodes of one YAML document; `where` (usually the file name) prefixes messages.
class YamlReader {
 public:
  explicit YamlReader(std::string where) : where_(std::move(where)) {}

  /// Throws ConfigError "WHERE:LINE: key 'KEY': PROBLEM (got NODE)" (":LINE" left out for a node without one).
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const;

  /// A scalar convertible to T (double, int, bool, std::string); `what` describes it for the message.
  template <class T>
  T scalar(const YAML::Node& node, const std::string& key, const char* what) const {
    if (!node.IsScalar()) fail(node, key, std::string("expected ") + what);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(node, key, std::string("expected ") + what);
    }
  }
  double number(const YAML::Node& node, const std::string& key) const { return scalar<double>(node, key, "a number"); }
  int integer(const YAML::Node& node, const std::string& key) const { return scalar<int>(node, key, "an integer"); }
  bool boolean(const YAML::Node& node, const std::string& key) const {
    return scalar<bool>(node, key, "true or false");
  }

  /// One of the named values: `choice(node, key, {{"gaussian", Kernel::gaussian}, {"bisquare", ...}})`;
  /// anything else fails with "expected gaussian or bisquare".
  template <class E>
  E choice(const YAML::Node& node, const std::string& key,
           std::initializer_list<std::pair<const char*, E>> options) const {
    std::string expected;
    std::size_t i = 0;
    for (const auto& o : options)
      expected += (i++ == 0 ? "" : (i == options.size() ? " or " : ", ")) + std::string(o.first);
    const std::string name = scalar<std::string>(node, key, expected.c_str());
    for (const auto& o : options) {
      if (name == o.first) return o.second;
    }
    fail(node, key, "expected " + expected);
  }

  /// Calls `f(key, value)` for every entry of the map `node` (`where` names it, e.g. "reference"),
  /// failing with "unknown key (expected one of: ...)" on keys not in `allowed`.
  void for_each_key(const YAML::Node& node, const std::string& where, const std::set<std::string>& allowed,
                    const std::function<void(const std::string&, const YAML::Node&)>& f) const;

  /// A number broadcast to `size` entries, or a list of exactly `size` numbers.
  Eigen::VectorXd vector(const YAML::Node& node, const std::string& key, int size) const;
  /// An n × n nested list of numbers.
  Eigen::MatrixXd matrix(const YAML::Node& node, const std::string& key, int n) const;

  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

}  // namespace mcnn::io
