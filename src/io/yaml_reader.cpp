#include "mcnn/io/yaml_reader.hpp"

#include "mcnn/io/printable.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/eventhandler.h>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace mcnn::io {

std::string read_config_text(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw std::runtime_error(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  if (!S_ISREG(st.st_mode))
    throw std::invalid_argument(
        fmt::format("{}: not a regular file (a directory, device or FIFO): not a configuration", path));
  if (static_cast<std::size_t>(st.st_size) > kMaxConfigBytes)
    throw std::invalid_argument(fmt::format("{}: {} bytes; configuration files are limited to {} MiB", path, st.st_size,
                                            kMaxConfigBytes >> 20));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw std::runtime_error(fmt::format("{}: read error", path));
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw std::invalid_argument(fmt::format("{}: a NUL byte at offset {}: not a text file", path, nul));
  return text;
}

namespace {
/// Throws ConfigError at the second occurrence of a key in any map below `node`.
void check_unique_keys(const YAML::Node& node, const std::string& where, const std::string& prefix) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : YAML::Dump(kv.first);
      const std::string full = prefix.empty() ? key : prefix + "." + key;
      if (!seen.insert(key).second) {
        const int line = kv.first.Mark().line + 1;
        throw ConfigError(where, line, full, "appears twice in the same map",
                          fmt::format("{}:{}: key '{}': appears twice in the same map", where, line, full));
      }
      check_unique_keys(kv.second, where, full);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) check_unique_keys(node[i], where, fmt::format("{}[{}]", prefix, i));
  }
}
}  // namespace

namespace {
/// Counts the documents of a YAML stream and notes where each of the first two starts.
struct DocumentStarts : YAML::EventHandler {
  int documents = 0;
  YAML::Mark first, second;
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 1) first = mark;
    if (documents == 2) second = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};
}  // namespace

YAML::Node parse_config(const std::string& text, const std::string& where) {
  YAML::Node root;
  try {
    // yaml-cpp 0.7's LoadAll never ends on a ',' outside a [...] or {...} list: its parser yields
    // empty documents that all start at the same place, for ever (found by fuzzing). So the documents
    // are counted first, with at most two parser steps, and that case is a syntax error.
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts starts;
    for (int step = 0; step < 2 && parser.HandleNextDocument(starts); ++step) {
    }
    if (starts.documents >= 2) {
      const int line = starts.second.line + 1;
      // A real second document starts with "---"; anything else is text the parser could not place.
      const auto pos = static_cast<std::size_t>(std::max(0, starts.second.pos));
      if (text.compare(pos, 3, "---") != 0) {
        const std::string token = pos < text.size() ? printable(text.substr(pos, 1)) : "end of text";
        const std::string problem = fmt::format("YAML syntax error: unexpected '{}' (outside a [...] or {{...}} list)",
                                                token);
        throw ConfigError(where, line, "", problem, fmt::format("{}:{}: {}", where, line, problem));
      }
      throw ConfigError(where, line, "", "a second YAML document",
                        fmt::format("{}:{}: a second YAML document: a configuration file holds one", where, line));
    }
    if (starts.documents == 0) return YAML::Node(YAML::NodeType::Null);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(where, e.mark.line + 1, "", "YAML syntax error: " + e.msg,
                      fmt::format("{}:{}: YAML syntax error: {}", where, e.mark.line + 1, e.msg));
  }
  check_unique_keys(root, where, "");
  return root;
}

YAML::Node load_config_file(const std::string& path) { return parse_config(read_config_text(path), path); }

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
  got = printable(got);
  const std::string at = key.empty() ? "" : fmt::format(" key '{}':", printable(key));
  // A whole section (a map or a list over several lines) is not repeated in the message.
  const bool section = (node.IsMap() || node.IsSequence()) && got.find('\n') != std::string::npos;
  throw ConfigError(where_, line, key, problem,
                    section ? fmt::format("{}:{} {}", place, at, problem)
                            : fmt::format("{}:{} {} (got {})", place, at, problem, got));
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
