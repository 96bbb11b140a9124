#pragma once
// An experiment file read as one YAML document: syntax errors with file and line, and its
// `extends:` chain resolved — each extended file (one name or a list) merged in order, then the
// file's own keys over them (maps merge key by key, anything else replaces; file names inside a file
// are made absolute relative to that file; a cycle is an error). Merged nodes are linked, not
// copied, so later messages keep the line of the file that set the key.

#include <yaml-cpp/yaml.h>

#include <string>

namespace mcnn::experiments {

struct ExperimentDocument {
  YAML::Node root;    ///< the resolved document
  std::string where;  ///< for messages: "FILE" or "FILE (extending A, B, ...)"
  std::string text;   ///< the file as given, or the resolved document emitted as YAML
};

/// Makes the file names of `doc` (plant.model, reference.file), relative to the file `path`, absolute.
void make_file_names_absolute(YAML::Node doc, const std::string& path);

/// Reads `path`; throws std::runtime_error (cannot open) or std::invalid_argument naming file and line.
ExperimentDocument read_experiment_document(const std::string& path);

}  // namespace mcnn::experiments
