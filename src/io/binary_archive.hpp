#pragma once
// Little-endian binary archives with a checksum, shared by the model and circuit file formats.
// Private header (src/). The archive interface matches the JSON archives of lwpr_serialization.cpp:
// scalar(key, T&), array(key, double*, size), vector(...), matrix(...), push/pop, count/item/end_item/end_list.

#include <Eigen/Core>
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <sstream>
#include <string>

namespace mcnn::io::detail {

/// Raised by the readers; turned into a runtime_error naming the file by the caller.
struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline std::uint64_t fnv1a(const char* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

template <class T>
void put_le(std::string& out, T v) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

class BinaryWriter {
 public:
  static constexpr bool reading = false;
  std::string out;
  void push(const char*) {}
  void pop() {}
  void item(int) {}
  void end_item() {}
  void end_list() {}
  void count(const char*, int& n) { put_le<std::int32_t>(out, n); }
  void scalar(const char*, int& v) { put_le<std::int32_t>(out, v); }
  void scalar(const char*, std::int64_t& v) { put_le<std::int64_t>(out, v); }
  void scalar(const char*, bool& v) { put_le<std::uint8_t>(out, v ? 1 : 0); }
  void scalar(const char*, double& v) { put_le<double>(out, v); }
  void scalar(const char*, std::string& v) {
    put_le<std::uint32_t>(out, static_cast<std::uint32_t>(v.size()));
    out.append(v);
  }
  void array(const char*, double* p, int size) {
    for (int i = 0; i < size; ++i) put_le<double>(out, p[i]);
  }
  void vector(const char* key, Eigen::VectorXd& v, int size) { array(key, v.data(), size); }
  void matrix(const char* key, Eigen::MatrixXd& m, int rows, int cols) { array(key, m.data(), rows * cols); }
};

class BinaryReader {
 public:
  static constexpr bool reading = true;
  BinaryReader(const char* data, std::size_t size) : data_(data), size_(size) {}
  void push(const char* key) { where_ = key; }
  void pop() {}
  void item(int) {}
  void end_item() {}
  void end_list() {}
  void count(const char* key, int& n) { scalar(key, n); }
  void scalar(const char* key, int& v) { v = get<std::int32_t>(key); }
  void scalar(const char* key, std::int64_t& v) { v = get<std::int64_t>(key); }
  void scalar(const char* key, bool& v) {
    const auto b = get<std::uint8_t>(key);
    if (b > 1) throw FormatError(fmt::format("{}: boolean byte {} is neither 0 nor 1", key, b));
    v = b == 1;
  }
  void scalar(const char* key, double& v) { v = finite(key, get<double>(key)); }
  void scalar(const char* key, std::string& v) {
    const auto len = get<std::uint32_t>(key);
    need(len, key);
    v.assign(data_ + pos_, len);
    pos_ += len;
  }
  void array(const char* key, double* p, int size) {
    for (int i = 0; i < size; ++i) p[i] = finite(key, get<double>(key));
  }
  void vector(const char* key, Eigen::VectorXd& v, int size) {
    v.resize(size);
    array(key, v.data(), size);
  }
  void matrix(const char* key, Eigen::MatrixXd& m, int rows, int cols) {
    m.resize(rows, cols);
    array(key, m.data(), rows * cols);
  }
  std::size_t position() const { return pos_; }

 private:
  void need(std::size_t n, const char* key) const {
    if (pos_ + n > size_) throw FormatError(fmt::format("truncated data while reading '{}' (offset {})", key, pos_));
  }
  template <class T>
  T get(const char* key) {
    need(sizeof(T), key);
    char bytes[sizeof(T)];
    std::memcpy(bytes, data_ + pos_, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
    pos_ += sizeof(T);
    T v;
    std::memcpy(&v, bytes, sizeof(T));
    return v;
  }
  static double finite(const char* key, double v) {
    if (!std::isfinite(v)) throw FormatError(fmt::format("'{}' holds a non-finite number", key));
    return v;
  }
  const char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  const char* where_ = "";
};
/// A standard random engine or distribution through its exact text form (operator<< / >>).
template <class A, class T>
void random_state(A& a, const char* key, T& x) {
  std::string text;
  if constexpr (!A::reading) {
    std::ostringstream out;
    out.precision(17);
    out << x;
    text = out.str();
  }
  a.scalar(key, text);
  if constexpr (A::reading) {
    std::istringstream in(text);
    in >> x;
    if (in.fail()) throw FormatError(fmt::format("'{}': not a random generator state", key));
  }
}

/// A versioned, checksummed container: magic (8 bytes) | int32 version | int64 payload size |
/// payload | uint64 FNV-1a of the payload. Used by every binary file of mcnn.
inline std::string seal(const char (&magic)[8], std::int32_t version, const std::string& payload) {
  std::string file(magic, 8);
  put_le<std::int32_t>(file, version);
  put_le<std::int64_t>(file, static_cast<std::int64_t>(payload.size()));
  file += payload;
  put_le<std::uint64_t>(file, fnv1a(payload.data(), payload.size()));
  return file;
}

/// The payload of a container written by `seal` with a version in [oldest, newest], and that version
/// in `version`; FormatError naming `what` ("circuit state") when the magic, the version, the size or
/// the checksum does not match.
inline std::string unseal(const std::string& bytes, const char (&magic)[8], std::int32_t oldest, std::int32_t newest,
                          const char* what, std::int32_t& version) {
  if (bytes.size() < 8 + 12 + 8 || std::memcmp(bytes.data(), magic, 8) != 0)
    throw FormatError(fmt::format("not an mcnn {} file", what));
  BinaryReader header(bytes.data() + 8, 12);
  int v = 0;
  header.scalar("version", v);
  if (v < oldest || v > newest)
    throw FormatError(oldest == newest
                          ? fmt::format("format version {} is not supported (this build reads version {})", v, newest)
                          : fmt::format("format version {} is not supported (this build reads versions {} to {})", v,
                                        oldest, newest));
  version = v;
  std::int64_t payload = 0;
  header.scalar("payload size", payload);
  const std::size_t start = 8 + 12;
  if (payload < 0 || bytes.size() != start + static_cast<std::size_t>(payload) + 8)
    throw FormatError("truncated or extended file");
  BinaryReader trailer(bytes.data() + start + payload, 8);
  std::int64_t checksum = 0;
  trailer.scalar("checksum", checksum);
  if (static_cast<std::uint64_t>(checksum) != fnv1a(bytes.data() + start, static_cast<std::size_t>(payload)))
    throw FormatError("checksum mismatch: the file is corrupt");
  return bytes.substr(start, static_cast<std::size_t>(payload));
}

/// `unseal` of exactly one version.
inline std::string unseal(const std::string& bytes, const char (&magic)[8], std::int32_t version, const char* what) {
  std::int32_t read = 0;
  return unseal(bytes, magic, version, version, what, read);
}

/// A sealed record of one format version whose payload `describe(writer)` writes (the state files of
/// plants, sensors and actuators).
template <class Describe>
std::string write_record(const char (&magic)[8], std::int32_t version, Describe&& describe) {
  BinaryWriter w;
  describe(w);
  return seal(magic, version, w.out);
}

/// Reads a record of `write_record`: unseals it, runs `describe(reader)`, which reads into the caller's
/// temporaries and may throw FormatError for bad values, and requires the whole payload to be read.
/// Any FormatError becomes std::runtime_error "cannot restore <what> '<where>': <why>", so the caller
/// commits its temporaries only once this returns.
template <class Describe>
void read_record(const std::string& bytes, const char (&magic)[8], std::int32_t version, const char* what,
                 const std::string& where, Describe&& describe) {
  try {
    const std::string payload = unseal(bytes, magic, version, what);
    BinaryReader r(payload.data(), payload.size());
    describe(r);
    if (r.position() != payload.size()) throw FormatError("trailing bytes");
  } catch (const FormatError& e) {
    throw std::runtime_error(fmt::format("cannot restore {} '{}': {}", what, where, e.what()));
  }
}

}  // namespace mcnn::io::detail
