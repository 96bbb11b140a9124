// Save/load of whole models: exact round trips in both formats, and clear errors that leave the
// caller's model untouched.
#include "learning/lwpr_test_support.hpp"
#include "../data/learning/fixture_stream.hpp"
#include "../test_temp.hpp"
#include "mcnn/io/atomic_file.hpp"
#include "mcnn/learning/lwpr_benchmarks.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <random>

namespace mcnn::learning {
namespace {
using testing::predict1;

std::string temp_path(const std::string& name) {
  const auto dir = mcnn::test::temp_dir() / "mcnn_serialization_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

Lwpr trained(LwprParameters p, int steps, std::uint64_t seed) {
  Lwpr m(p);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(2), y(1);
  for (int i = 0; i < steps; ++i) {
    x << u(rng), u(rng);
    y << cross_function(x[0], x[1]);
    EXPECT_TRUE(succeeded(m.update(x, y)));
  }
  return m;
}

/// Continues both models on the same stream and checks they stay bit-identical.
void expect_identical_futures(Lwpr& a, Lwpr& b) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(2), y(1);
  for (int i = 0; i < 1000; ++i) {
    x << u(rng), u(rng);
    ASSERT_EQ(predict1(a, x), predict1(b, x)) << i;
    y << cross_function(x[0], x[1]);
    ASSERT_TRUE(succeeded(a.update(x, y)));
    ASSERT_TRUE(succeeded(b.update(x, y)));
  }
  EXPECT_EQ(a.num_receptive_fields(0), b.num_receptive_fields(0));
}

class LwprRoundTrip : public ::testing::TestWithParam<std::tuple<bool, bool, std::string>> {};

TEST_P(LwprRoundTrip, ReloadedModelPredictsAndLearnsBitForBit) {
  const auto [diag_only, meta, extension] = GetParam();
  LwprParameters p = cross_benchmark_parameters();
  p.diag_only = diag_only;
  p.meta = meta;
  p.norm_in << 1.5, 0.75;
  p.capacity = 16;  // forces growth before saving
  Lwpr original = trained(p, 2000, 3);
  const std::string path = temp_path("model" + extension);
  original.save(path);
  Lwpr loaded = Lwpr::load(path);
  EXPECT_EQ(loaded.n_data(), original.n_data());
  EXPECT_EQ(loaded.capacity_growths(), original.capacity_growths());
  expect_identical_futures(original, loaded);
}

INSTANTIATE_TEST_SUITE_P(Formats, LwprRoundTrip,
                         ::testing::Values(std::make_tuple(true, false, ".bin"), std::make_tuple(true, false, ".json"),
                                           std::make_tuple(false, true, ".bin"),
                                           std::make_tuple(false, true, ".json")));

/// Expects load_into(path) to throw a message containing `what`, and `m` to be unchanged.
void expect_rejected(Lwpr& m, const std::string& path, const std::string& what) {
  const Eigen::VectorXd probe = testing::vec({0.2, -0.4});
  const double before = predict1(m, probe);
  const auto fields = m.num_receptive_fields(0);
  try {
    m.load_into(path);
    ADD_FAILURE() << "loading " << path << " should have failed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << "the message must name the file: " << e.what();
  }
  EXPECT_EQ(predict1(m, probe), before);
  EXPECT_EQ(m.num_receptive_fields(0), fields);
}

TEST(LwprSerialization, DamagedFilesGiveClearErrorsAndLeaveTheModelUntouched) {
  Lwpr source = trained(cross_benchmark_parameters(), 500, 1);
  Lwpr target = trained(cross_benchmark_parameters(), 300, 2);
  const std::string good = temp_path("good.bin");
  source.save(good);
  const std::string bytes = io::read_file(good);

  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x5a);
  io::write_file_atomically(temp_path("flipped.bin"), flipped);
  expect_rejected(target, temp_path("flipped.bin"), "checksum mismatch");

  io::write_file_atomically(temp_path("truncated.bin"), bytes.substr(0, bytes.size() - 100));
  expect_rejected(target, temp_path("truncated.bin"), "truncated");

  std::string version = bytes;
  version[8] = 7;  // the version field follows the 8-byte magic
  io::write_file_atomically(temp_path("version.bin"), version);
  expect_rejected(target, temp_path("version.bin"), "version 7 is not supported");

  io::write_file_atomically(temp_path("garbage.bin"), "hello world");
  expect_rejected(target, temp_path("garbage.bin"), "neither an mcnn binary model nor valid JSON");

  expect_rejected(target, temp_path("does_not_exist.bin"), "cannot open");

  LwprParameters other = LwprParameters::defaults(3, 1);
  Lwpr three_inputs(other);
  three_inputs.save(temp_path("three.bin"));
  expect_rejected(target, temp_path("three.bin"), "it has 3 inputs and 1 outputs, this model 2 and 1");

  const std::string json_path = temp_path("good.json");
  source.save(json_path);
  nlohmann::json unsealed = nlohmann::json::parse(io::read_file(json_path));
  unsealed.erase("checksum");  // edited on purpose: the state is checked value by value
  std::string json = unsealed.dump(1);
  const auto pos = json.find("\"beta0\"");
  ASSERT_NE(pos, std::string::npos);
  std::string renamed = json;
  renamed.replace(pos, 7, "\"betaX\"");
  io::write_file_atomically(temp_path("missing_key.json"), renamed);
  expect_rejected(target, temp_path("missing_key.json"), "missing key 'state.outputs[0].receptive_fields[0].beta0'");
  std::string wrong_type = json;
  const auto pos2 = wrong_type.find("\"n_reg\": ");
  wrong_type.replace(pos2, 9, "\"n_reg\": \"two\", \"x\": ");
  io::write_file_atomically(temp_path("wrong_type.json"), wrong_type);
  expect_rejected(target, temp_path("wrong_type.json"),
                  "'state.outputs[0].receptive_fields[0].n_reg' must be an integer");
}

TEST(LwprSerialization, AJsonStateNoUpdateCouldProduceIsRefused) {
  // The JSON format carries a checksum, which a user editing a model on purpose removes; a loaded
  // state is also checked value by value. These values were once accepted (issue: reliability).
  Lwpr source = trained(cross_benchmark_parameters(), 500, 1);
  Lwpr target = trained(cross_benchmark_parameters(), 300, 2);
  const std::string path = temp_path("state.json");
  source.save(path);
  nlohmann::json good = nlohmann::json::parse(io::read_file(path));
  // A changed value under the checksum is refused as such.
  nlohmann::json changed = good;
  changed["state"]["outputs"][0]["receptive_fields"][3]["beta0"] = 0.125;
  io::write_file_atomically(temp_path("changed.json"), changed.dump(1));
  expect_rejected(target, temp_path("changed.json"), "checksum mismatch: the file changed since mcnn wrote it");
  good.erase("checksum");  // edited on purpose from here on
  const auto edited = [&](const char* key, double value) {
    nlohmann::json j = good;
    j["state"]["outputs"][0]["receptive_fields"][3][key][0] = value;
    const std::string file = temp_path(std::string("edited_") + key + ".json");
    io::write_file_atomically(file, j.dump());
    return file;
  };
  expect_rejected(target, edited("lambda", 5.0), "output 0, receptive field 3: lambda[0] = 5 not in (0, 1]");
  expect_rejected(target, edited("sum_w", -1.0), "output 0, receptive field 3: sum_w[0] = -1 not > 0");
  expect_rejected(target, edited("n_data", -5.0), "output 0, receptive field 3: n_data[0] = -5 < 0");
  expect_rejected(target, edited("SSs2", -1e-3), "SSs2[0] = -0.001 < 0");
  expect_rejected(target, edited("var_x", -2.0), "var_x[0] = -2 < 0");
  expect_rejected(target, edited("metric", 0.0), "metric M[0][0] = 0");
  nlohmann::json counters = good;
  counters["state"]["n_data"] = -3;
  io::write_file_atomically(temp_path("counters.json"), counters.dump());
  expect_rejected(target, temp_path("counters.json"), "state: negative counter (n_data -3");
  nlohmann::json params = good;
  params["parameters"]["w_gen"] = 1.5;
  io::write_file_atomically(temp_path("params.json"), params.dump());
  expect_rejected(target, temp_path("params.json"), "w_gen");
  // The file as written, and without its checksum, load to the same model.
  Lwpr again = Lwpr::load(path);
  expect_identical_futures(source, again);
  io::write_file_atomically(temp_path("unsealed.json"), good.dump(1));
  Lwpr unsealed = Lwpr::load(temp_path("unsealed.json"));
  Lwpr source_again = Lwpr::load(path);
  expect_identical_futures(source_again, unsealed);
}

TEST(LwprSerialization, VersionOneFilesLoadAndContinueAsTheyDidBefore) {
  // tests/data/learning/README.md: a model in format version 1 (before max_fields; commit fc36983),
  // binary and JSON, and the predictions that code made after 20 more samples of the stream
  // (fixture_stream.hpp).
  const std::vector<double> expected{
      -0x1.7db46095f7a24p-1, 0x1.fcab8cdf4f925p+1, -0x1.2bee33de9b3f3p-2, 0x1.fb23939948ff4p+1, 0x1.495e3e1874e51p-2,
      0x1.fab09cd2465d7p+1,  0x1.c880db6bd6e5ap-1, 0x1.f8563c8d6ad33p+1,  0x1.42de3dca29418p+0, 0x1.eee79e8896df8p+1};
  for (const char* file : {"lwpr_v1_after_60.bin", "lwpr_v1_after_60.json"}) {
    Lwpr m = Lwpr::load(std::string(MCNN_TEST_DATA_DIR "/learning/") + file);
    EXPECT_EQ(m.parameters().max_fields, 0) << file;  // absent from version 1: no limit, as that code had
    EXPECT_EQ(m.num_receptive_fields(0), 7) << file;
    EXPECT_EQ(m.num_receptive_fields(1), 7) << file;
    EXPECT_EQ(fixtures::continue_and_predict(m, 60), expected) << file;
    EXPECT_FALSE(m.parameters().nearest_offset) << file;  // absent before version 3
    // Saved again, it is a file of today's version that loads to the same bits.
    EXPECT_EQ(Lwpr::from_binary(m.to_binary(), "memory").to_binary(), m.to_binary());
  }
  // A version this build does not read is named.
  EXPECT_EQ(fixtures::error_of_version<Lwpr>(
                Lwpr::load(MCNN_TEST_DATA_DIR "/learning/lwpr_v1_after_60.bin").to_binary(), 5, "new.bin"),
            "cannot load LWPR model 'new.bin': format version 5 is not supported (this build reads versions 1 "
            "to 4)");
}

TEST(LwprSerialization, VersionTwoAndThreeFilesLoadAndContinueAsTheyDidBefore) {
  // tests/data/learning/README.md: models in format version 2 (before nearest_offset; commit 9d07503,
  // max_fields 5) and 3 (before recycle_fields; commit f313893, max_fields 5, nearest_offset), binary and
  // JSON, and the predictions that code made after 20 more samples (the same for both: every probe lies
  // where fields are active).
  const std::vector<double> expected{
      -0x1.79e6d070c297bp-1, 0x1.016abe7c64172p+2, -0x1.98e5c503ca039p-3, 0x1.fd0708a7ab426p+1, 0x1.7c06b7939d5eap-2,
      0x1.f95ceb32dabbcp+1,  0x1.c616a1d04d3e5p-1, 0x1.f6e4c4f281bc1p+1,  0x1.48b69f623fd91p+0, 0x1.f490b2c432dfep+1};
  for (const char* file :
       {"lwpr_v2_after_60.bin", "lwpr_v2_after_60.json", "lwpr_v3_after_60.bin", "lwpr_v3_after_60.json"}) {
    Lwpr m = Lwpr::load(std::string(MCNN_TEST_DATA_DIR "/learning/") + file);
    const bool version_three = std::string(file).find("_v3_") != std::string::npos;
    EXPECT_EQ(m.parameters().max_fields, 5) << file;
    EXPECT_EQ(m.parameters().nearest_offset, version_three) << file;  // absent from version 2: false
    EXPECT_FALSE(m.parameters().recycle_fields) << file;              // absent from both: as that code behaved
    EXPECT_EQ(m.num_receptive_fields(0), 5) << file;
    EXPECT_EQ(fixtures::continue_and_predict(m, 60), expected) << file;
  }
}

TEST(LwprSerialization, SavingIsAtomic) {
  Lwpr m = trained(cross_benchmark_parameters(), 200, 4);
  const auto dir = std::filesystem::path(temp_path("atomic_dir"));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "model.bin").string();
  io::write_file_atomically(path, "previous content");
  m.save(path);
  EXPECT_NO_THROW((void)Lwpr::load(path));
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1) << "no temporary file may be left behind";
  EXPECT_THROW(m.save((dir / "missing_subdir" / "model.bin").string()), std::runtime_error);
}

}  // namespace
}  // namespace mcnn::learning
