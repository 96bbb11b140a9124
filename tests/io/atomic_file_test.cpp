#include "mcnn/io/atomic_file.hpp"
#include "../test_temp.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>

namespace mcnn::io {
namespace {

TEST(AtomicFile, ReplacesContentAndLeavesNoTemporaryFile) {
  const auto dir = mcnn::test::temp_dir() / "mcnn_atomic_test";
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

TEST(AtomicFile, RefusesToReplaceWhatIsNotARegularFile) {
  // A FIFO or a directory at the output path was replaced by a regular file (as root, /dev/null too).
  const auto dir = mcnn::test::temp_dir() / "mcnn_atomic_special";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "folder");
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {fifo, (dir / "folder").string(), std::string("/dev/null")}) {
    try {
      write_file_atomically(path, "x");
      ADD_FAILURE() << path;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  EXPECT_TRUE(std::filesystem::is_directory(dir / "folder"));
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator{}), 2);
}

TEST(AtomicFile, WritesThroughASymbolicLinkToItsTarget) {
  const auto dir = mcnn::test::temp_dir() / "mcnn_atomic_link";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "data");
  write_file_atomically((dir / "data" / "real.txt").string(), "old");
  std::filesystem::create_symlink("data/real.txt", dir / "link.txt");  // a relative link
  write_file_atomically((dir / "link.txt").string(), "new");
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.txt"));  // the link stays
  EXPECT_EQ(read_file((dir / "data" / "real.txt").string()), "new");
  std::filesystem::create_symlink(dir / "data" / "missing.txt", dir / "dangling.txt");  // to a new file
  write_file_atomically((dir / "dangling.txt").string(), "created");
  EXPECT_EQ(read_file((dir / "data" / "missing.txt").string()), "created");
  std::filesystem::create_symlink(dir / "data", dir / "dirlink");  // to a directory: refused
  EXPECT_THROW(write_file_atomically((dir / "dirlink").string(), "x"), std::runtime_error);
}

}  // namespace
}  // namespace mcnn::io
