#include "mcnn/cerebellum/replay.hpp"

#include "mcnn/cerebellum/circuit.hpp"
#include "mcnn/io/atomic_file.hpp"
#include "mcnn/io/csv_table.hpp"

#include <fmt/format.h>

#include <array>
#include <type_traits>
#include <utility>
#include <stdexcept>
#include <vector>

namespace mcnn::cerebellum {

long replay_stream(const CircuitParameters& params, const std::string& input_csv, const std::string& output_csv) {
  const io::CsvTable in = io::read_csv_table(input_csv);
  const int N = params.joints, C = params.channels, D = params.inputs;
  const bool external = params.granular == kExternalGranular;
  std::vector<int> mf_col, teach_col, err_col, pf_col;
  for (int i = 1; i <= D; ++i) mf_col.push_back(in.column(fmt::format("mf{}", i)));
  for (int n = 1; n <= N; ++n) teach_col.push_back(in.column(fmt::format("teach{}", n)));
  for (int n = 1; n <= N; ++n) {
    for (int c = 1; c <= C; ++c) err_col.push_back(in.column(fmt::format("e{}_{}", n, c)));
  }
  if (external) {
    for (int n = 1; n <= N; ++n) pf_col.push_back(in.column(fmt::format("pf{}", n)));
  }

  Circuit circuit(params);
  const CircuitState& s = circuit.state();
  // Columns: the outputs, then per microcircuit the weights and the per-channel signals, then per joint
  // the per-joint signals marked for the replay (names from PlasticityRules and CircuitState's table).
  const std::vector<SignalColumn> per_channel = channel_columns(s, in_replay, true);
  const std::vector<SignalColumn> per_joint = joint_columns(s, in_replay);
  std::string out;
  for (int n = 1; n <= N; ++n) out += fmt::format("{}dcn{}", n > 1 ? "," : "", n);
  for (int n = 1; n <= N; ++n) {
    for (int c = 1; c <= C; ++c) {
      for (const SignalColumn& col : per_channel) out += fmt::format(",{}_{}_{}", col.name, n, c);
    }
  }
  for (int n = 1; n <= N; ++n) {
    for (const SignalColumn& col : per_joint) out += fmt::format(",{}_{}", col.name, n);
  }
  out += '\n';

  Eigen::VectorXd mf(D), teach(N), pf(N), y(N);
  Eigen::MatrixXd e(N, C);
  for (Eigen::Index r = 0; r < in.data.rows(); ++r) {
    for (int i = 0; i < D; ++i) mf[i] = in.data(r, mf_col[static_cast<std::size_t>(i)]);
    for (int n = 0; n < N; ++n) teach[n] = in.data(r, teach_col[static_cast<std::size_t>(n)]);
    for (int n = 0; n < N; ++n) {
      for (int c = 0; c < C; ++c) e(n, c) = in.data(r, err_col[static_cast<std::size_t>(n * C + c)]);
    }
    CircuitStatus st;
    if (external) {
      for (int n = 0; n < N; ++n) pf[n] = in.data(r, pf_col[static_cast<std::size_t>(n)]);
      st = circuit.tick(mf, teach, e, pf, y);
    } else {
      st = circuit.tick(mf, teach, e, y);
    }
    if (!succeeded(st))
      throw std::runtime_error(fmt::format("{}: tick {} (data row {}): {}", input_csv, r + 1, r + 1, describe(st)));
    for (int n = 0; n < N; ++n) out += fmt::format("{}{:.17g}", n ? "," : "", y[n]);
    for (int n = 0; n < N; ++n) {
      for (int c = 0; c < C; ++c) {
        for (const SignalColumn& col : per_channel) out += fmt::format(",{:.17g}", (*col.matrix)(n, c));
      }
    }
    for (int n = 0; n < N; ++n) {
      for (const SignalColumn& col : per_joint) {
        if (col.real) out += fmt::format(",{:.17g}", (*col.real)[n]);
        if (col.integer) out += fmt::format(",{}", (*col.integer)[n]);
      }
    }
    out += '\n';
  }
  io::write_file_atomically(output_csv, out);
  return static_cast<long>(in.data.rows());
}

}  // namespace mcnn::cerebellum
