#include "mcnn/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace mcnn::io {
namespace {

TEST(AtomicFile, ReplacesContentAndLeavesNoTemporaryFile) {
  const auto dir = std::filesystem::temp_directory_path() / "mcnn_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "f.txt").string();
  write_file_atomically(path, "one");
  write_file_atomically(path, std::string("two\0three", 9));
  EXPECT_EQ(read_file(path), std::string("two\0three", 9));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator{}), 1);
}

TEST(AtomicFile, FailureNamesThePath) {
  try {
    write_file_atomically("/nonexistent_dir/x.txt", "x");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/x.txt"), std::string::npos);
  }
}

}  // namespace
}  // namespace mcnn::io
