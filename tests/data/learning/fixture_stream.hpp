#pragma once
// The sample stream of the format fixtures in this folder (README.md), shared by the programs that
// wrote them (built against old commits) and by the tests that check today's code against them.

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcnn::fixtures {

/// Input t of the stream: (sin 0.37t, cos(0.23t + 1)).
inline Eigen::VectorXd stream_x(int t) {
  Eigen::VectorXd x(2);
  x << std::sin(0.37 * t), std::cos(0.23 * t + 1.0);
  return x;
}

/// The target of input x: (sin 2x₁ + x₂/2, 3 + cos x₁x₂).
inline Eigen::VectorXd stream_y(const Eigen::VectorXd& x) {
  Eigen::VectorXd y(2);
  y << std::sin(2 * x[0]) + 0.5 * x[1], 3 + std::cos(x[0] * x[1]);
  return y;
}

/// Learns samples [from, from + 20) of the stream, then returns the predictions (both outputs) at the
/// five inputs 1000…1004. An update or prediction that fails gives an empty list.
template <class Model>
std::vector<double> continue_and_predict(Model& m, int from) {
  for (int t = from; t < from + 20; ++t) {
    if (!succeeded(m.update(stream_x(t), stream_y(stream_x(t))))) return {};
  }
  std::vector<double> out;
  Eigen::VectorXd y(2);
  for (int k = 0; k < 5; ++k) {
    if (!succeeded(m.predict(stream_x(1000 + k), y))) return {};
    out.push_back(y[0]);
    out.push_back(y[1]);
  }
  return out;
}

/// The error of Model::from_binary(bytes, WHERE) for `bytes` relabelled as format `version` (the
/// low byte of the little-endian int32 after the 8-byte magic), or "(accepted)".
template <class Model>
std::string error_of_version(std::string bytes, int version, const std::string& where) {
  bytes[8] = static_cast<char>(version);
  try {
    (void)Model::from_binary(bytes, where);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace mcnn::fixtures
