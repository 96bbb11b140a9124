#include "mcnn/io/column_selection.hpp"

#include <gtest/gtest.h>

namespace mcnn::io {
namespace {

TEST(ColumnSelection, RangesAndListsBecomeZeroBasedIndicesInOrder) {
  EXPECT_EQ(parse_column_selection("1-4"), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(parse_column_selection("1,3,5-7"), (std::vector<int>{0, 2, 4, 5, 6}));
  EXPECT_EQ(parse_column_selection("13"), (std::vector<int>{12}));
}

TEST(ColumnSelection, EntriesMayBeTheHeadersNames) {
  const std::vector<std::string> names{"t", "q-1", "tau"};
  EXPECT_EQ(parse_column_selection("tau,1,q-1", 3, names), (std::vector<int>{2, 0, 1}));
  EXPECT_EQ(parse_column_selection("2-3", 3, names), (std::vector<int>{1, 2}));
  try {
    (void)parse_column_selection("qdot", 3, names);
    ADD_FAILURE() << "an unknown name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "column selection 'qdot': 'qdot' is not a column number or a name in the header");
  }
}

TEST(ColumnSelection, BadSelectionsAreExplained) {
  const auto message = [](const std::string& s, int n) {
    try {
      (void)parse_column_selection(s, n);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("", 0), "column selection is empty");
  EXPECT_EQ(message("1,,2", 0), "column selection '1,,2': empty entry");
  EXPECT_EQ(message("a-3", 0), "column selection 'a-3': 'a-3' is not a column number");
  EXPECT_EQ(message("5-2", 0), "column selection '5-2': range '5-2' is reversed");
  EXPECT_EQ(message("0", 0), "column selection '0': columns are numbered from 1 (got 0)");
  EXPECT_EQ(message("1-19", 18), "column selection '1-19': column 19 does not exist (the file has 18 columns)");
}

}  // namespace
}  // namespace mcnn::io
