#include "mcnn/io/numeric_table.hpp"
#include "../test_temp.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mcnn::io {
namespace {

std::string write(const std::string& name, const std::string& content) {
  const auto path = (mcnn::test::temp_dir() / name).string();
  std::ofstream(path) << content;
  return path;
}

std::string error_of(const std::string& content) {
  const std::string path = write("mcnn_table_error.txt", content);
  try {
    (void)read_numeric_table(path);
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    return msg.substr(msg.find(':') + 1);  // drop the (temporary) path
  }
  return "(no error)";
}

TEST(NumericTable, ReadsWhitespaceAndCommaSeparatedRowsSkippingCommentsAndBlankLines) {
  const auto t = read_numeric_table(write("mcnn_table.txt", "# header\n1 2\t3\n\n4,5 , 6\n  -7.5e-1 8 9  \n"));
  ASSERT_EQ(t.data.rows(), 3);
  ASSERT_EQ(t.data.cols(), 3);
  EXPECT_EQ(t.data(1, 1), 5.0);
  EXPECT_EQ(t.data(2, 0), -0.75);
}

TEST(NumericTable, ErrorsNameLineAndColumn) {
  EXPECT_EQ(error_of("1 2 3\n4 x 6\n"), "2: column 2: 'x' is not a number");
  EXPECT_EQ(error_of("1 2 3\n4 5\n"), "2: row has 2 columns, expected 3 (as in the first data row)");
  EXPECT_EQ(error_of("1,,3\n"), "1: column 2: empty field");
  EXPECT_EQ(error_of("1 nan 3\n"), "1: column 2: 'nan' is not a finite number");
  EXPECT_EQ(error_of("1 2 1e999\n"), "1: column 3: '1e999' is not a finite number");
  EXPECT_EQ(error_of("# only a comment\n"), " no data rows");
  EXPECT_THROW((void)read_numeric_table("/nonexistent/file.txt"), std::runtime_error);
}

TEST(NumericTable, EveryLineEndingSeparatesRows) {
  // CR-only files (old Mac) were read as one row.
  for (const std::string& text : {std::string("1 2\n3 4\n5 6\n"), std::string("1 2\r\n3 4\r\n5 6\r\n"),
                                  std::string("1 2\r3 4\r5 6"), std::string("1 2\r\n3 4\r5 6\n")}) {
    const auto t = read_numeric_table(write("mcnn_table_eol.txt", text));
    ASSERT_EQ(t.data.rows(), 3);
    EXPECT_EQ(t.data(2, 1), 6.0);
  }
  EXPECT_EQ(error_of("1 2\r3 x\r"), "2: column 2: 'x' is not a number");
}

TEST(NumericTable, AFirstRowWithoutNumbersIsTheHeader) {
  const auto t = read_numeric_table(write("mcnn_table_header.csv", "# made by pandas\nx1,x2,y\n1,2,3\n4,5,6\n"));
  EXPECT_EQ(t.columns, (std::vector<std::string>{"x1", "x2", "y"}));
  ASSERT_EQ(t.data.rows(), 2);
  EXPECT_EQ(t.data(1, 2), 6.0);
  EXPECT_TRUE(read_numeric_table(write("mcnn_table_plain.txt", "1 2\n")).columns.empty());
  EXPECT_EQ(error_of("a b c\n1 2\n"), "2: row has 2 columns, expected 3 (as in the header)");
  // A first row with one number is data with a typo, not a header; a second header is data too.
  EXPECT_EQ(error_of("x1 2 y\n"), "1: column 1: 'x1' is not a number");
  EXPECT_EQ(error_of("a b\n1 2\nc d\n"), "3: column 1: 'c' is not a number");
  EXPECT_EQ(error_of("a b\n"), " no data rows");
  EXPECT_EQ(error_of("a,,b\n1,2,3\n"), "1: column 1: 'a' is not a number") << "a header has no empty names";
}

TEST(NumericTable, ControlBytesInMessagesAreEscaped) {
  EXPECT_EQ(error_of("1 \x1b[31mred 3\n"), "1: column 2: '\\x1b[31mred' is not a number");
}

}  // namespace
}  // namespace mcnn::io
