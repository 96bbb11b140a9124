#pragma once
/// @file
/// A private temporary folder for one test process. ctest runs the tests of one binary as parallel
/// processes (and CI may run two builds' tests at once), so fixed names under /tmp collide: one test
/// reads the file another has just rewritten. The folder is removed when the process exits.

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace mcnn::test {

/// temp_directory_path() / "mcnn_test_<pid>", created on first use and removed at exit.
inline const std::filesystem::path& temp_dir() {
  struct Folder {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("mcnn_test_" + std::to_string(static_cast<long>(::getpid())));
    Folder() { std::filesystem::create_directories(path); }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}

}  // namespace mcnn::test
