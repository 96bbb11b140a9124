// Parsing configuration text (io/yaml_reader.hpp): syntax errors with file and line, one document,
// unique keys — and inputs that once hung the parser (fuzz/regressions/) end with an error.
#include "mcnn/io/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <string>

namespace mcnn::io {
namespace {

std::string error_of(const std::string& text) {
  try {
    (void)parse_config(text, "f.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ParseConfig, ACommaOutsideAListIsASyntaxErrorNotAnEndlessLoop) {
  // yaml-cpp 0.7's LoadAll yields empty documents for ever on these (found by fuzz_circuit_yaml).
  EXPECT_EQ(error_of(","), "f.yaml:1: YAML syntax error: unexpected ',' (outside a [...] or {...} list)");
  EXPECT_EQ(error_of("# a comment\n# another\n,\n"),
            "f.yaml:3: YAML syntax error: unexpected ',' (outside a [...] or {...} list)");
  EXPECT_EQ(error_of("[1, 2], 3"), "f.yaml:1: YAML syntax error: unexpected ',' (outside a [...] or {...} list)");
}

TEST(ParseConfig, OneDocumentWithUniqueKeys) {
  EXPECT_EQ(parse_config("a: 1\nb: [1, 2]\n", "f.yaml")["b"][1].as<int>(), 2);
  EXPECT_TRUE(parse_config("", "f.yaml").IsNull());
  EXPECT_TRUE(parse_config("# only a comment\n", "f.yaml").IsNull());
  EXPECT_EQ(error_of("a: 1\n---\nb: 2\n"), "f.yaml:2: a second YAML document: a configuration file holds one");
  EXPECT_NE(error_of("a: 1\na: 2\n").find("f.yaml:2"), std::string::npos) << error_of("a: 1\na: 2\n");
  EXPECT_EQ(error_of("a: [1, 2\n"), "f.yaml:2: YAML syntax error: end of sequence flow not found");
}

}  // namespace
}  // namespace mcnn::io
