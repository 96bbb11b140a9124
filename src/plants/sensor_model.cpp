#include "mcnn/plants/sensor_model.hpp"

#include "io/binary_archive.hpp"
#include "mcnn/io/field_yaml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace mcnn::plants {

SensorModel::SensorModel(int joints, SensorParameters p) : p_(p) {
  if (joints < 1) throw std::invalid_argument("sensor model: needs at least one joint");
  if (p.position_noise < 0.0 || p.velocity_noise < 0.0 || p.delay < 0) {
    throw std::invalid_argument(fmt::format("sensor model: noise amplitudes and delay must be >= 0 (got {}, {}, {})",
                                            p.position_noise, p.velocity_noise, p.delay));
  }
  q_line_ = Eigen::MatrixXd::Zero(joints, p.delay + 1);
  v_line_ = Eigen::MatrixXd::Zero(joints, p.delay + 1);
  q_out_ = Eigen::VectorXd::Zero(joints);
  qdot_out_ = Eigen::VectorXd::Zero(joints);
  reset(0);
}

void SensorModel::reset(std::uint64_t seed) {
  rng_.seed(seed);
  uniform_.reset();
  normal_.reset();
  head_ = -1;
  filled_ = 0;
}

double SensorModel::draw(double amplitude) noexcept {
  if (amplitude == 0.0) return 0.0;
  switch (p_.noise) {
    case NoiseKind::uniform:
      return amplitude * uniform_(rng_);
    case NoiseKind::gaussian:
      return amplitude * normal_(rng_);
    case NoiseKind::none:
      return 0.0;
  }
  return 0.0;
}

void SensorModel::sense(const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qdot) noexcept {
  const int slots = p_.delay + 1;
  head_ = (head_ + 1) % slots;
  q_line_.col(head_) = q;
  v_line_.col(head_) = qdot;
  if (filled_ == 0) {  // fill the line with the first state
    for (int i = 0; i < slots; ++i) {
      q_line_.col(i) = q;
      v_line_.col(i) = qdot;
    }
  }
  filled_ = std::min(filled_ + 1, slots);
  const int oldest = (head_ + 1) % slots;  // the state of d ticks ago
  for (Eigen::Index n = 0; n < q.size(); ++n) {
    q_out_[n] = q_line_(n, oldest) + draw(p_.position_noise);
    qdot_out_[n] = v_line_(n, oldest) + draw(p_.velocity_noise);
  }
}

namespace {
constexpr char kSensorMagic[8] = {'M', 'C', 'N', 'N', 'S', 'E', 'N', 'S'};

/// The sensor's random generators, as saved.
struct Generators {
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> uniform;
  std::normal_distribution<double> normal;
};

template <class A, class Model>
void describe(A& a, Model& m, Eigen::MatrixXd& q_line, Eigen::MatrixXd& v_line, Eigen::VectorXd& q_out,
              Eigen::VectorXd& v_out, int& head, int& filled) {
  const int n = static_cast<int>(q_out.size()), slots = static_cast<int>(q_line.cols());
  a.scalar("head", head);
  a.scalar("filled", filled);
  a.matrix("q line", q_line, n, slots);
  a.matrix("qdot line", v_line, n, slots);
  a.vector("q", q_out, n);
  a.vector("qdot", v_out, n);
  io::detail::random_state(a, "rng", m.rng);
  io::detail::random_state(a, "uniform", m.uniform);
  io::detail::random_state(a, "normal", m.normal);
}
}  // namespace

std::string SensorModel::save_state() const {
  Eigen::MatrixXd q_line = q_line_, v_line = v_line_;
  Eigen::VectorXd q_out = q_out_, v_out = qdot_out_;
  int head = head_, filled = filled_;
  Generators m{rng_, uniform_, normal_};
  return io::detail::write_record(kSensorMagic, 1,
                                  [&](auto& w) { describe(w, m, q_line, v_line, q_out, v_out, head, filled); });
}

void SensorModel::restore_state(const std::string& bytes, const std::string& where) {
  Eigen::MatrixXd q_line = q_line_, v_line = v_line_;
  Eigen::VectorXd q_out = q_out_, v_out = qdot_out_;
  int head = 0, filled = 0;
  Generators m;
  io::detail::read_record(bytes, kSensorMagic, 1, "sensor state", where, [&](auto& r) {
    describe(r, m, q_line, v_line, q_out, v_out, head, filled);
    if (head < -1 || head >= q_line.cols() || filled < 0 || filled > q_line.cols())
      throw io::detail::FormatError("bad delay-line indices");
  });
  q_line_ = q_line;
  v_line_ = v_line;
  q_out_ = q_out;
  qdot_out_ = v_out;
  head_ = head;
  filled_ = filled;
  rng_ = m.rng;
  uniform_ = m.uniform;
  normal_ = m.normal;
}

SensorParameters SensorParameters::from_yaml(const io::YamlReader& rd, const YAML::Node& section) {
  SensorParameters p;
  io::read_fields(rd, section, "sensors.", p);
  return p;
}

}  // namespace mcnn::plants
