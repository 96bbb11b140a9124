// The sealed state records of plants, sensors and actuators (src/io/binary_archive.hpp's
// write_record / read_record): a record round-trips, and a bad one is refused naming the state and
// the place, leaving the object as it was.
#include "io/binary_archive.hpp"
#include "mcnn/plants/sensor_model.hpp"
#include "mcnn/plants/torque_disturbance.hpp"

#include <gtest/gtest.h>

#include <string>

namespace mcnn::io::detail {
namespace {

constexpr char kMagic[8] = {'M', 'C', 'N', 'N', 'T', 'E', 'S', 'T'};

/// The message of the runtime_error `f` throws ("" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(StateRecord, RoundTripsAndRefusesTrailingBytesAnotherMagicAndBadValues) {
  int a = 7;
  double b = -2.5;
  const std::string record = write_record(kMagic, 1, [&](auto& w) {
    w.scalar("a", a);
    w.scalar("b", b);
  });
  int a2 = 0;
  double b2 = 0.0;
  const auto read_both = [&](auto& r) {
    r.scalar("a", a2);
    r.scalar("b", b2);
  };
  read_record(record, kMagic, 1, "test state", "here", read_both);
  EXPECT_EQ(a2, 7);
  EXPECT_EQ(b2, -2.5);
  // A reader that reads less than the record holds: trailing bytes.
  EXPECT_EQ(
      error_of([&] { read_record(record, kMagic, 1, "test state", "f.state", [&](auto& r) { r.scalar("a", a2); }); }),
      "cannot restore test state 'f.state': trailing bytes");
  // Another magic, another version, a flipped payload byte.
  constexpr char kOther[8] = {'M', 'C', 'N', 'N', 'O', 'T', 'H', 'R'};
  EXPECT_EQ(error_of([&] { read_record(record, kOther, 1, "test state", "f", read_both); }),
            "cannot restore test state 'f': not an mcnn test state file");
  EXPECT_NE(error_of([&] { read_record(record, kMagic, 2, "test state", "f", read_both); }).find("format version 1"),
            std::string::npos);
  std::string corrupt = record;
  corrupt[8 + 12] ^= 1;
  EXPECT_NE(error_of([&] { read_record(corrupt, kMagic, 1, "test state", "f", read_both); }).find("checksum"),
            std::string::npos);
  // A value check inside the reader is reported the same way.
  EXPECT_EQ(error_of([&] {
              read_record(record, kMagic, 1, "test state", "f", [&](auto& r) {
                read_both(r);
                if (a2 != 8) throw FormatError("a must be 8");
              });
            }),
            "cannot restore test state 'f': a must be 8");
}

TEST(StateRecord, ASensorRefusesAnotherStateAndKeepsItsOwn) {
  using plants::SensorModel;
  const plants::SensorParameters delayed{plants::NoiseKind::gaussian, 0.0, 0.1, 2};
  SensorModel sensor(2, delayed), twin(2, delayed);
  sensor.reset(3);
  twin.reset(3);
  for (int k = 0; k < 5; ++k) {
    sensor.sense(Eigen::Vector2d(k, -k), Eigen::Vector2d(0.5 * k, 1.0));
    twin.sense(Eigen::Vector2d(k, -k), Eigen::Vector2d(0.5 * k, 1.0));
  }
  plants::TorqueDisturbance disturbance(2);
  SensorModel three(3, delayed);
  EXPECT_EQ(error_of([&] { sensor.restore_state(disturbance.save_state(), "d.state"); }),
            "cannot restore sensor state 'd.state': not an mcnn sensor state file");
  EXPECT_NE(error_of([&] {
              sensor.restore_state(three.save_state(), "s3.state");
            }).find("cannot restore sensor state 's3.state'"),
            std::string::npos);
  std::string truncated = twin.save_state();
  truncated.pop_back();
  EXPECT_EQ(error_of([&] { sensor.restore_state(truncated, "t.state"); }),
            "cannot restore sensor state 't.state': truncated or extended file");
  // Nothing of the failed restores reached it: it continues as its twin, noise included.
  sensor.sense(Eigen::Vector2d(9.0, 9.0), Eigen::Vector2d::Zero());
  twin.sense(Eigen::Vector2d(9.0, 9.0), Eigen::Vector2d::Zero());
  EXPECT_EQ(sensor.q(), twin.q());
  EXPECT_EQ(sensor.qdot(), twin.qdot());
  // A good restore makes a fresh sensor continue as the original.
  SensorModel fresh(2, delayed);
  fresh.restore_state(sensor.save_state(), "s.state");
  fresh.sense(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d::Zero());
  sensor.sense(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d::Zero());
  EXPECT_EQ(fresh.q(), sensor.q());
  EXPECT_EQ(fresh.qdot(), sensor.qdot());
}

}  // namespace
}  // namespace mcnn::io::detail
