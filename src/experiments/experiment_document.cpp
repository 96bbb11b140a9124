#include "experiments/experiment_document.hpp"

#include "mcnn/io/yaml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace mcnn::experiments {

namespace {

using io::YamlReader;

std::string read_text(const std::string& path) { return io::read_config_text(path); }

YAML::Node parse_text(const std::string& text, const std::string& path) { return io::parse_config(text, path); }

/// Whether both maps name a `type` and the names differ (a plant, reference or granular layer of another
/// kind, whose keys are not the base's).
bool types_differ(const YAML::Node& base, const YAML::Node& over) {
  const YAML::Node a = base["type"], b = over["type"];
  return a && b && a.IsScalar() && b.IsScalar() && a.Scalar() != b.Scalar();
}

/// Merges `over` into `base` in place: maps merge key by key, except that a map whose `type` differs
/// from the base map's replaces it; anything else replaces. Nodes of `over` are linked, not copied, so
/// they keep their line numbers for error messages.
void merge_into(YAML::Node base, const YAML::Node& over, const char* skip = nullptr) {
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    if (skip && key == skip) continue;
    // A const lookup: yaml-cpp's non-const operator[] leaves an undefined entry for a missing key,
    // which hides a pair inserted later from every later lookup.
    const YAML::Node slot = static_cast<const YAML::Node&>(base)[key];
    if (slot && slot.IsMap() && kv.second.IsMap() && !types_differ(slot, kv.second)) {
      merge_into(base[key], kv.second);
    } else if (slot) {
      base[key] = kv.second;
    } else {
      base.force_insert(kv.first, kv.second);  // the key node too, with its line
    }
  }
}

/// The document of `path` with its `extends:` files (one name or a list, merged in order, then the
/// file's own keys over them; paths relative to the extending file) resolved recursively. `chain`
/// collects the files read, for messages; a file that extends itself through others is an error.
YAML::Node resolve_extends(const std::string& path, std::vector<std::string> ancestors,
                           std::vector<std::string>& chain) {
  const std::string canonical = std::filesystem::weakly_canonical(path).string();
  if (std::find(ancestors.begin(), ancestors.end(), canonical) != ancestors.end()) {
    throw std::invalid_argument(
        fmt::format("{}: 'extends' forms a cycle ({} -> {})", path, fmt::join(ancestors, " -> "), canonical));
  }
  ancestors.push_back(canonical);
  if (std::find(chain.begin(), chain.end(), path) == chain.end()) chain.push_back(path);
  YAML::Node doc = parse_text(read_text(path), path);
  // File names inside an extended file are relative to that file: make them absolute before merging.
  make_file_names_absolute(doc, path);
  const YAML::Node base_name = doc.IsMap() ? doc["extends"] : YAML::Node();
  if (!base_name) return doc;
  const YamlReader rd(path);
  std::vector<YAML::Node> names;
  if (base_name.IsSequence()) {
    for (const auto& item : base_name) names.push_back(item);
  } else {
    names.push_back(base_name);
  }
  YAML::Node base;
  bool first = true;
  for (const YAML::Node& name : names) {
    const std::string file = rd.scalar<std::string>(name, "extends", "a file name or a list of file names");
    const auto base_path = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file)
                                                                     : std::filesystem::path(path).parent_path() / file;
    if (!std::filesystem::exists(base_path))
      rd.fail(name, "extends", fmt::format("file not found: {}", base_path.string()));
    const YAML::Node next = resolve_extends(base_path.lexically_normal().string(), ancestors, chain);
    if (first) {
      base = next;
      first = false;
      if (!base.IsMap()) rd.fail(name, "extends", "an extended file must be a map of keys");
    } else if (base.IsMap() && next.IsMap()) {
      merge_into(base, next);
    } else {
      rd.fail(name, "extends", "an extended file must be a map of keys");
    }
  }
  merge_into(base, doc, "extends");
  return base;
}

}  // namespace

void make_file_names_absolute(YAML::Node doc, const std::string& path) {
  for (const auto& [section, key] : {std::pair{"plant", "model"}, std::pair{"reference", "file"}}) {
    // Const lookups only: yaml-cpp's non-const operator[] leaves an undefined entry for a missing key,
    // which hides the pair a later merge inserts (a base file without `plant:` lost the plant).
    const YAML::Node& view = doc;
    if (!view.IsMap() || !view[section] || !view[section].IsMap() || !view[section][key] ||
        !view[section][key].IsScalar())
      continue;
    const std::filesystem::path file = doc[section][key].as<std::string>();
    if (file.is_relative())
      doc[section][key] =
          std::filesystem::absolute(std::filesystem::path(path).parent_path() / file).lexically_normal().string();
  }
}

ExperimentDocument read_experiment_document(const std::string& path) {
  ExperimentDocument doc;
  doc.text = read_text(path);
  doc.root = parse_text(doc.text, path);
  doc.where = path;
  if (doc.root.IsMap() && doc.root["extends"]) {
    std::vector<std::string> chain;
    doc.root = resolve_extends(path, {}, chain);
    doc.where = fmt::format("{} (extending {})", path, fmt::join(chain.begin() + 1, chain.end(), ", "));
    YAML::Emitter emitter;
    emitter << doc.root;
    doc.text = std::string("# ") + doc.where + " resolved\n" + emitter.c_str() + "\n";
  }
  return doc;
}

}  // namespace mcnn::experiments
