#include "mcnn/experiments/output_manifest.hpp"

#include "mcnn/io/atomic_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace mcnn::experiments {

namespace {

namespace fs = std::filesystem;

constexpr const char* kManifest = "manifest.json";
constexpr const char* kWrittenBy = "mcnn";

/// A plain file name: no folder part, not "." or "..", not the manifest itself.
bool plain_name(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name != "." && name != ".." && name != kManifest &&
         name.find('\0') == std::string::npos;
}

}  // namespace

std::vector<std::string> read_output_manifest(const std::string& dir) {
  const fs::path path = fs::path(dir) / kManifest;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) return {};
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error(fmt::format(
        "{}: {}; mcnn removes the files its manifest lists before writing into a folder again (remove it, or "
        "use another output folder)",
        path.string(), why));
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(io::read_file(path.string()));
  } catch (const nlohmann::json::exception&) {
    fail("not a manifest written by mcnn (not JSON)");
  }
  if (!j.is_object() || j.value("written_by", "") != kWrittenBy || !j.contains("files") || !j["files"].is_array())
    fail("not a manifest written by mcnn");
  std::vector<std::string> files;
  for (const auto& f : j["files"]) {
    if (!f.is_string() || !plain_name(f.get<std::string>()))
      fail(fmt::format("lists {}, not a plain file name", f.dump()));
    files.push_back(f.get<std::string>());
  }
  return files;
}

void remove_listed_outputs(const std::string& dir) {
  const std::vector<std::string> files = read_output_manifest(dir);
  for (const std::string& name : files) {
    const fs::path p = fs::path(dir) / name;
    std::error_code ec;
    const fs::file_status s = fs::symlink_status(p, ec);
    if (!fs::exists(s)) continue;
    if (!fs::is_regular_file(s) && !fs::is_symlink(s))
      throw std::runtime_error(
          fmt::format("{}: listed in {} but not a regular file: left as it is; remove it or "
                      "use another output folder",
                      p.string(), (fs::path(dir) / kManifest).string()));
    fs::remove(p);
  }
  fs::remove(fs::path(dir) / kManifest);
}

void write_output_manifest(const std::string& dir, const std::vector<std::string>& files) {
  std::vector<std::string> names;
  for (const std::string& f : files) {
    if (!plain_name(f)) throw std::invalid_argument(fmt::format("manifest: '{}' is not a plain file name", f));
    if (std::find(names.begin(), names.end(), f) == names.end()) names.push_back(f);
  }
  const nlohmann::json j = {{"written_by", kWrittenBy}, {"files", names}};
  io::write_file_atomically((fs::path(dir) / kManifest).string(), j.dump(1) + "\n");
}

}  // namespace mcnn::experiments
