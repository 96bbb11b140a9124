// Field tables: every declared field is read into its own member and no other, bounds and sizes are
// checked where they are read, and the errors are typed (io::ConfigError with file, line and key).
#include "mcnn/cerebellum/circuit_parameters.hpp"
#include "../test_temp.hpp"
#include "mcnn/experiments/experiment_config.hpp"
#include "io/binary_archive.hpp"
#include "mcnn/io/atomic_file.hpp"
#include "mcnn/io/field_archive.hpp"
#include "mcnn/io/field_yaml.hpp"
#include "mcnn/learning/lwpr_parameters.hpp"
#include "mcnn/plants/mujoco_plant.hpp"
#include "mcnn/plants/pendulum.hpp"
#include "mcnn/plants/two_link_arm.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <type_traits>

namespace mcnn::io {
namespace {

/// For every double field of Owner: a file that sets only that field to a distinct value changes
/// that member and leaves every other field at its default.
template <class Owner>
void expect_each_key_lands_in_its_own_field(const Owner& defaults) {
  int index = 0;
  for_each_field(Owner::fields(), [&](const auto& target) {
    using T = typename std::decay_t<decltype(target)>::value_type;
    if constexpr (std::is_same_v<T, double>) {
      const double value = 0.125 + 0.001 * ++index;  // inside every field's bounds, different from every default
      Owner o = defaults;
      const YamlReader rd("t.yaml");
      read_fields(rd, YAML::Load(fmt::format("{}: {}", target.name, value)), "", o);
      EXPECT_EQ(target.of(o), value) << target.name;
      for_each_field(Owner::fields(), [&](const auto& other) {
        using U = typename std::decay_t<decltype(other)>::value_type;
        if constexpr (std::is_same_v<U, double>) {
          if (other.name != target.name) {
            EXPECT_EQ(other.of(o), other.of(defaults)) << target.name << " wrote " << other.name;
          }
        }
      });
    }
  });
  EXPECT_GE(index, 3);
}

TEST(FieldTable, EveryKeyLandsInItsOwnFieldAndNoOther) {
  expect_each_key_lands_in_its_own_field(plants::TwoLinkArmParameters{});
  expect_each_key_lands_in_its_own_field(plants::PendulumParameters{});
  learning::LwprParameters lwpr = learning::LwprParameters::defaults(2, 1);
  lwpr.w_prune = 0.9;  // so that 0.126.. differs from every default
  expect_each_key_lands_in_its_own_field(lwpr);
  expect_each_key_lands_in_its_own_field(cerebellum::PfPcRule{});
  expect_each_key_lands_in_its_own_field(cerebellum::IoDcnRule{});
}

TEST(FieldTable, NamesAreUniqueAndDocumented) {
  const auto check = [](const auto& table) {
    std::set<std::string_view> seen;
    for_each_field(table, [&](const auto& f) {
      EXPECT_TRUE(seen.insert(f.name).second) << "duplicate field " << f.name;
      EXPECT_FALSE(f.doc.empty()) << f.name << " has no doc";
    });
  };
  check(learning::LwprParameters::fields());
  check(cerebellum::CircuitParameters::fields());
  check(cerebellum::JointParameters::fields());
  check(plants::TwoLinkArmParameters::fields());
  check(plants::MujocoPlantParameters::fields());
  check(plants::MujocoPlantParameters::HeldJoint::fields());
}

/// A struct whose binary format gained `added` in version 2.
struct Versioned {
  double first = 1.0;
  int added = 7;
  double last = 3.0;
  static constexpr auto fields() {
    return std::make_tuple(field("first", &Versioned::first, "a"), field("added", &Versioned::added, "b").since(2),
                           field("last", &Versioned::last, "c"));
  }
};

TEST(FieldTable, AFieldMarkedSinceAVersionIsAbsentFromOlderFormatsAndKeepsItsDefault) {
  Versioned written{0.5, 9, 0.25};
  detail::BinaryWriter v1, v2;
  describe_fields<detail::FormatError>(v1, written, 1);
  describe_fields<detail::FormatError>(v2, written, 2);
  EXPECT_EQ(v1.out.size(), 16u);  // two doubles
  EXPECT_EQ(v2.out.size(), 20u);  // and the int32 between them
  Versioned from_v1, from_v2;
  detail::BinaryReader r1(v1.out.data(), v1.out.size()), r2(v2.out.data(), v2.out.size());
  describe_fields<detail::FormatError>(r1, from_v1, 1);
  describe_fields<detail::FormatError>(r2, from_v2);  // the default: the newest format
  EXPECT_EQ(r1.position(), 16u);
  EXPECT_EQ(from_v1.first, 0.5);
  EXPECT_EQ(from_v1.added, 7);  // not in version 1: the default
  EXPECT_EQ(from_v1.last, 0.25);
  EXPECT_EQ(from_v2.added, 9);
  EXPECT_EQ(from_v2.last, 0.25);
}

TEST(FieldTable, BoundsDescribeThemselvesAndRejectNonFiniteValues) {
  EXPECT_EQ(positive.describe(), "finite and > 0");
  EXPECT_EQ(non_negative.describe(), "finite and >= 0");
  EXPECT_EQ((Bounds{0.0, 1.0, true, false}).describe(), "in (0, 1]");
  EXPECT_TRUE(positive.contains(1e-300));
  EXPECT_FALSE(positive.contains(0.0));
  EXPECT_FALSE(any_finite.contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(any_finite.contains(std::nan("")));
  learning::LwprParameters p = learning::LwprParameters::defaults(2, 1);
  p.tau_lambda = 1.5;
  EXPECT_THROW(
      {
        try {
          check_bounds(p, "LWPR parameter ");
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "LWPR parameter tau_lambda must be in [0, 1] (got 1.5)");
          throw;
        }
      },
      std::invalid_argument);
}

TEST(FieldTable, ConfigurationErrorsAreTypedWithFileLineAndKey) {
  const auto dir = mcnn::test::temp_dir() / "mcnn_field_table_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bad.yaml").string();
  write_file_atomically(path,
                        "extends: " MCNN_SOURCE_DIR "/examples/arm2_IV.yaml\nplant:\n  type: two_link_arm\n  m1: -2\n");
  try {
    (void)experiments::load_experiment(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key, "plant.m1");
    EXPECT_EQ(e.line, 4);
    EXPECT_EQ(e.message, "must be finite and > 0");
    EXPECT_NE(e.file.find("bad.yaml"), std::string::npos) << e.file;
  }
}

}  // namespace
}  // namespace mcnn::io
