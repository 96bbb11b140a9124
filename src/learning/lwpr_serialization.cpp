// Saving and loading whole LWPR models: a versioned, checksummed binary format and a readable JSON
// format. Both are produced from one description of the model's contents (`describe_*` below), so
// the two formats cannot drift apart.

#include "io/binary_archive.hpp"
#include "lwpr_geometry.hpp"
#include "lwpr_state.hpp"
#include "mcnn/io/atomic_file.hpp"
#include "mcnn/io/field_archive.hpp"
#include "mcnn/learning/lwpr.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcnn::learning {

Lwpr lwpr_from_state(std::unique_ptr<LwprState> state);

namespace {

using io::detail::BinaryReader;
using io::detail::BinaryWriter;
using io::detail::fnv1a;
using io::detail::FormatError;

constexpr char kMagic[8] = {'M', 'C', 'N', 'N', 'L', 'W', 'P', 'R'};
/// The format version of both the binary and the JSON files (2: max_fields; 3: nearest_offset).
constexpr std::int32_t kVersion = 4;
/// The oldest version read: version 1 is version 2 without `max_fields` (Field::since), i.e. 0, and
/// versions 1 and 2 lack `nearest_offset` (false).
constexpr std::int32_t kOldestVersion = 1;
constexpr const char* kJsonFormat = "mcnn-lwpr";

// ---- one description of the contents, used by all four archives ------------------------------
// Archive interface: scalar(key, T&), array(key, double*, size), vector(key, VectorXd&, size),
// matrix(key, MatrixXd&, rows, cols), push(key) / pop() to enter and leave a named object,
// count(key, int&) before a list, item(i) / end_item() for its elements.

/// `version`: of the file read (fields it predates keep their defaults); writers use the newest.
template <class A>
void describe_parameters(A& a, LwprParameters& p, int version = std::numeric_limits<int>::max()) {
  a.push("parameters");
  io::describe_fields<FormatError>(a, p, version);  // the field table's order is the format's order
  a.pop();
}

template <class A>
void describe_field(A& a, LwprState& st, OutputFields& of, int k) {
  const int n = st.params.n_in;
  const int nm = st.n_metric;
  const Field f = st.field(of, k);
  const FieldLayout& L = st.layout;
  int n_reg = f.n_reg();
  bool trustworthy = f.trustworthy();
  a.scalar("n_reg", n_reg);
  if constexpr (A::reading) {
    if (n_reg < 1 || n_reg > n)
      throw FormatError(fmt::format("receptive field {}: n_reg={} not in [1, {}]", k, n_reg, n));
    set_n_reg(f, n_reg);
  }
  a.scalar("trustworthy", trustworthy);
  if constexpr (A::reading) set_trustworthy(f, trustworthy);
  double* center = st.ws.dx.data();  // the centre is stored dimension-major: gather it
  for (int j = 0; j < n; ++j) center[j] = of.center_at(k, j);
  a.array("center", center, n);
  if constexpr (A::reading) {
    for (int j = 0; j < n; ++j) of.center_at(k, j) = center[j];
  }
  a.array("metric", of.metric.data() + static_cast<std::size_t>(k) * nm, nm);
  a.scalar("beta0", f.beta0());
  a.scalar("sum_e2", f.sum_e2());
  a.scalar("SSp", f.SSp());
  const struct {
    const char* name;
    int offset, size;
  } segments[] = {
      {"mean_x", L.mean_x, n},
      {"var_x", L.var_x, n},
      {"slope", L.slope, n},
      {"U", L.U, n * n},
      {"P", L.P, n * n},
      {"SXresYres", L.SXresYres, n * n},
      {"SSXres", L.SSXres, n * n},
      {"beta", L.beta, n},
      {"SSs2", L.SSs2, n},
      {"SSYres", L.SSYres, n},
      {"sum_w", L.sum_w, n},
      {"sum_e_cv2", L.sum_e_cv2, n},
      {"n_data", L.n_data, n},
      {"lambda", L.lambda, n},
      {"H", L.H, n},
      {"r", L.r, n},
      {"alpha", L.alpha, nm},
      {"b", L.b, nm},
      {"h", L.h, nm},
  };
  for (const auto& seg : segments) a.array(seg.name, f.base + seg.offset, seg.size);
}

template <class A>
void describe_state(A& a, LwprState& st) {
  a.push("state");
  a.scalar("n_data", st.n_data);
  a.scalar("capacity_growths", st.capacity_growths);
  a.scalar("field_resets", st.field_resets);
  int n_out = st.params.n_out;
  a.count("outputs", n_out);
  if constexpr (A::reading) {
    if (n_out != st.params.n_out)
      throw FormatError(fmt::format("state.outputs: {} entries for n_out={}", n_out, st.params.n_out));
  }
  for (int i = 0; i < n_out; ++i) {
    OutputFields& of = st.outputs[static_cast<std::size_t>(i)];
    a.item(i);
    a.scalar("n_pruned", of.n_pruned);
    a.count("receptive_fields", of.count);
    if constexpr (A::reading) {
      if (of.count < 0 || of.count > 10000000)
        throw FormatError(fmt::format("output {}: implausible field count {}", i, of.count));
      st.allocate_slots(of, of.count);
    }
    for (int k = 0; k < of.count; ++k) {
      a.item(k);
      describe_field(a, st, of, k);
      a.end_item();
    }
    a.end_list();
    a.end_item();
  }
  a.end_list();
  a.pop();
}

// ---- JSON archives -----------------------------------------------------------------------------

class JsonWriter {
 public:
  static constexpr bool reading = false;
  nlohmann::json root = nlohmann::json::object();
  JsonWriter() { stack_.push_back(&root); }
  void push(const char* key) { stack_.push_back(&(*stack_.back())[key]); }
  void pop() { stack_.pop_back(); }
  void count(const char* key, int&) {
    nlohmann::json& list = (*stack_.back())[key];
    list = nlohmann::json::array();
    stack_.push_back(&list);
  }
  void item(int) {
    nlohmann::json& list = *stack_.back();
    list.push_back(nlohmann::json::object());
    stack_.push_back(&list.back());
  }
  void end_item() { stack_.pop_back(); }
  void end_list() { stack_.pop_back(); }
  template <class T>
  void scalar(const char* key, T& v) {
    (*stack_.back())[key] = v;
  }
  void array(const char* key, double* p, int size) { (*stack_.back())[key] = std::vector<double>(p, p + size); }
  void vector(const char* key, Eigen::VectorXd& v, int size) { array(key, v.data(), size); }
  void matrix(const char* key, Eigen::MatrixXd& m, int rows, int cols) {
    nlohmann::json rows_json = nlohmann::json::array();
    for (int i = 0; i < rows; ++i) {
      std::vector<double> row(static_cast<std::size_t>(cols));
      for (int j = 0; j < cols; ++j) row[static_cast<std::size_t>(j)] = m(i, j);
      rows_json.push_back(row);
    }
    (*stack_.back())[key] = rows_json;
  }

 private:
  std::vector<nlohmann::json*> stack_;
};

class JsonReader {
 public:
  static constexpr bool reading = true;
  explicit JsonReader(const nlohmann::json& root) { stack_.push_back({&root, ""}); }
  void push(const char* key) { stack_.push_back({&member(key), path(key)}); }
  void pop() { stack_.pop_back(); }
  void count(const char* key, int& n) {
    const nlohmann::json& list = member(key);
    if (!list.is_array()) throw FormatError(fmt::format("'{}' must be a list", path(key)));
    n = static_cast<int>(list.size());
    stack_.push_back({&list, path(key)});
  }
  void item(int i) {
    const auto& [list, where] = stack_.back();
    stack_.push_back({&(*list)[static_cast<std::size_t>(i)], fmt::format("{}[{}]", where, i)});
  }
  void end_item() { stack_.pop_back(); }
  void end_list() { stack_.pop_back(); }
  void scalar(const char* key, int& v) { v = typed<int>(key, &nlohmann::json::is_number_integer, "an integer"); }
  void scalar(const char* key, std::int64_t& v) {
    v = typed<std::int64_t>(key, &nlohmann::json::is_number_integer, "an integer");
  }
  void scalar(const char* key, bool& v) { v = typed<bool>(key, &nlohmann::json::is_boolean, "true or false"); }
  void scalar(const char* key, double& v) { v = typed<double>(key, &nlohmann::json::is_number, "a number"); }
  void scalar(const char* key, std::string& v) { v = typed<std::string>(key, &nlohmann::json::is_string, "a string"); }
  void array(const char* key, double* p, int size) {
    const nlohmann::json& a = member(key);
    numbers(a, path(key), p, size);
  }
  void vector(const char* key, Eigen::VectorXd& v, int size) {
    v.resize(size);
    array(key, v.data(), size);
  }
  void matrix(const char* key, Eigen::MatrixXd& m, int rows, int cols) {
    const nlohmann::json& a = member(key);
    if (!a.is_array() || static_cast<int>(a.size()) != rows) {
      throw FormatError(fmt::format("'{}' must be a list of {} rows", path(key), rows));
    }
    m.resize(rows, cols);
    std::vector<double> row(static_cast<std::size_t>(cols));
    for (int i = 0; i < rows; ++i) {
      numbers(a[static_cast<std::size_t>(i)], fmt::format("{}[{}]", path(key), i), row.data(), cols);
      for (int j = 0; j < cols; ++j) m(i, j) = row[static_cast<std::size_t>(j)];
    }
  }

 private:
  std::string path(const char* key) const {
    return stack_.back().second.empty() ? std::string(key) : stack_.back().second + "." + key;
  }
  const nlohmann::json& member(const char* key) const {
    const nlohmann::json& obj = *stack_.back().first;
    if (!obj.is_object() || !obj.contains(key)) throw FormatError(fmt::format("missing key '{}'", path(key)));
    return obj[key];
  }
  template <class T>
  T typed(const char* key, bool (nlohmann::json::*check)() const noexcept, const char* what) const {
    const nlohmann::json& v = member(key);
    if (!(v.*check)()) throw FormatError(fmt::format("'{}' must be {} (got {})", path(key), what, v.dump()));
    return v.get<T>();
  }
  static void numbers(const nlohmann::json& a, const std::string& where, double* p, int size) {
    if (!a.is_array() || static_cast<int>(a.size()) != size) {
      throw FormatError(fmt::format("'{}' must be a list of {} numbers", where, size));
    }
    for (int i = 0; i < size; ++i) {
      const auto& v = a[static_cast<std::size_t>(i)];
      if (!v.is_number()) throw FormatError(fmt::format("'{}[{}]' must be a number (got {})", where, i, v.dump()));
      p[i] = v.get<double>();
    }
  }
  std::vector<std::pair<const nlohmann::json*, std::string>> stack_;
};

/// The JSON format's checksum: FNV-1a of the document's compact text (keys sorted, numbers printed
/// round-trip exact, so the text of a parsed document is the text that was written) as 16 hex digits.
std::string json_checksum(const nlohmann::json& content) {
  const std::string text = content.dump();
  return fmt::format("{:016x}", fnv1a(text.data(), text.size()));
}

// ---- loading -----------------------------------------------------------------------------------

/// What the model's own updates keep true, checked on every loaded state (a damaged or hand-edited
/// file is refused, never used): every stored number finite; counters ≥ 0; per projection r < n_reg
/// forgetting λ_r in (0, 1], weights Σw_r > 0, data counts n_r ≥ 0 and the sums of squares Σs², Σe_cv² ≥ 0; input
/// variances ≥ 0; the metric factor M with no zero on its diagonal (docs/model.md §1).
void check_state(const LwprState& st) {
  const int n = st.params.n_in, nm = st.n_metric;
  if (st.n_data < 0 || st.capacity_growths < 0 || st.field_resets < 0)
    throw FormatError(fmt::format("state: negative counter (n_data {}, capacity_growths {}, field_resets {})",
                                  st.n_data, st.capacity_growths, st.field_resets));
  for (std::size_t i = 0; i < st.outputs.size(); ++i) {
    const OutputFields& of = st.outputs[i];
    if (of.n_pruned < 0) throw FormatError(fmt::format("output {}: n_pruned {} < 0", i, of.n_pruned));
    for (int k = 0; k < of.count; ++k) {
      const ConstField f = st.field(of, k);
      const auto fail = [&](const std::string& what) {
        throw FormatError(fmt::format("output {}, receptive field {}: {}", i, k, what));
      };
      for (int o = 0; o < st.layout.stride; ++o) {
        if (!std::isfinite(f.base[o])) fail(fmt::format("a stored value is not finite ({})", f.base[o]));
      }
      for (int j = 0; j < n; ++j) {
        if (!std::isfinite(of.center_at(k, j))) fail("its centre is not finite");
        if (!(f.var_x()[j] >= 0.0)) fail(fmt::format("var_x[{}] = {} < 0", j, f.var_x()[j]));
      }
      const int R = f.n_reg();
      for (int r = 0; r < R; ++r) {
        const double lambda = f.lambda()[r], sum_w = f.sum_w()[r], n_data = f.n_data()[r];
        if (!(lambda > 0.0 && lambda <= 1.0)) fail(fmt::format("lambda[{}] = {} not in (0, 1]", r, lambda));
        if (!(sum_w > 0.0)) fail(fmt::format("sum_w[{}] = {} not > 0", r, sum_w));
        if (!(n_data >= 0.0)) fail(fmt::format("n_data[{}] = {} < 0", r, n_data));
        for (const auto& [name, v] : {std::pair{"SSs2", f.SSs2()[r]}, std::pair{"sum_e_cv2", f.sum_e_cv2()[r]}}) {
          if (!(v >= 0.0)) fail(fmt::format("{}[{}] = {} < 0", name, r, v));
        }
      }
      const double* M = of.metric.data() + static_cast<std::size_t>(k) * nm;
      for (int m = 0; m < nm; ++m) {
        if (!std::isfinite(M[m])) fail("its metric is not finite");
      }
      for (int j = 0; j < n; ++j) {
        // diagonal metric: M_jj; full: row j of the packed upper triangle starts with M_jj
        const double Mjj = st.params.diag_only ? M[j] : M[detail::packed_row(j, n)];
        if (Mjj == 0.0) fail(fmt::format("metric M[{}][{}] = 0: a degenerate receptive field", j, j));
      }
    }
  }
}

template <class Reader>
std::unique_ptr<LwprState> read_state(Reader& reader, int version) {
  LwprParameters p;
  describe_parameters(reader, p, version);
  std::unique_ptr<LwprState> st;
  try {
    st = std::make_unique<LwprState>(p);
  } catch (const std::invalid_argument& e) {
    throw FormatError(e.what());
  }
  describe_state(reader, *st);
  check_state(*st);
  // Derived data.
  for (auto& of : st->outputs) {
    if (p.diag_only) {
      for (int k = 0; k < of.count; ++k) {
        for (int j = 0; j < p.n_in; ++j) {
          const double m = of.metric[static_cast<std::size_t>(k) * p.n_in + j];
          of.diag_at(k, j) = m * m;
        }
      }
    }
  }
  return st;
}

std::unique_ptr<LwprState> parse_model(const std::string& path, const std::string& bytes) {
  try {
    if (bytes.size() >= sizeof(kMagic) && std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) == 0) {
      std::int32_t version = 0;
      const std::string payload = io::detail::unseal(bytes, kMagic, kOldestVersion, kVersion, "LWPR model", version);
      BinaryReader body(payload.data(), payload.size());
      auto st = read_state(body, version);
      if (body.position() != payload.size()) throw FormatError("trailing bytes after the model");
      return st;
    }
    nlohmann::json root;
    try {
      root = nlohmann::json::parse(bytes);
    } catch (const nlohmann::json::parse_error& e) {
      throw FormatError(fmt::format("neither an mcnn binary model nor valid JSON: {}", e.what()));
    }
    if (!root.is_object() || root.value("format", std::string()) != kJsonFormat) {
      throw FormatError(
          fmt::format("JSON document is not an mcnn LWPR model (key 'format' must be \"{}\")", kJsonFormat));
    }
    const nlohmann::json version = root.value("version", nlohmann::json());
    if (!version.is_number_integer() || version.get<std::int64_t>() < kOldestVersion ||
        version.get<std::int64_t>() > kVersion) {
      throw FormatError(fmt::format("JSON format version {} is not supported (this build reads versions {} to {})",
                                    version.is_null() ? "missing" : version.dump(), kOldestVersion, kVersion));
    }
    if (root.contains("checksum")) {  // written by save_json; a hand-edited model drops it
      const nlohmann::json& sum = root["checksum"];
      nlohmann::json content = root;
      content.erase("checksum");
      if (!sum.is_string() || sum.get<std::string>() != json_checksum(content))
        throw FormatError(
            "checksum mismatch: the file changed since mcnn wrote it (to load a model edited on purpose, remove "
            "its 'checksum' key; the state is then checked value by value)");
    }
    JsonReader reader(root);
    return read_state(reader, version.get<int>());
  } catch (const FormatError& e) {
    throw std::runtime_error(fmt::format("cannot load LWPR model '{}': {}", path, e.what()));
  }
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string Lwpr::to_binary() const {
  BinaryWriter body;
  describe_parameters(body, state_->params);
  describe_state(body, *state_);
  return io::detail::seal(kMagic, kVersion, body.out);
}

Lwpr Lwpr::from_binary(const std::string& bytes, const std::string& where) {
  return lwpr_from_state(parse_model(where, bytes));
}

void Lwpr::save_binary(const std::string& path) const { io::write_file_atomically(path, to_binary()); }

void Lwpr::save_json(const std::string& path) const {
  JsonWriter w;
  w.root["format"] = kJsonFormat;
  w.root["version"] = kVersion;
  describe_parameters(w, state_->params);
  describe_state(w, *state_);
  w.root["checksum"] = json_checksum(w.root);
  io::write_file_atomically(path, w.root.dump(1) + "\n");
}

void Lwpr::save(const std::string& path) const {
  if (ends_with(path, ".json")) {
    save_json(path);
  } else {
    save_binary(path);
  }
}

Lwpr Lwpr::load(const std::string& path) { return lwpr_from_state(parse_model(path, io::read_file(path))); }

void Lwpr::load_into(const std::string& path) {
  auto st = parse_model(path, io::read_file(path));
  if (st->params.n_in != n_in() || st->params.n_out != n_out()) {
    throw std::runtime_error(
        fmt::format("cannot load LWPR model '{}': it has {} inputs and {} outputs, this model {} and {}", path,
                    st->params.n_in, st->params.n_out, n_in(), n_out()));
  }
  state_ = std::move(st);
}

}  // namespace mcnn::learning
