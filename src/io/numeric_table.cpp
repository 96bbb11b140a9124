#include "mcnn/io/numeric_table.hpp"

#include "io/text_lines.hpp"
#include "mcnn/io/printable.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mcnn::io {

namespace {
bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/// Splits one line into fields; a comma ends a field, blanks around it are ignored.
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  const std::size_t n = line.size();
  bool expect_field = false;  // after a comma a field must follow
  while (true) {
    while (i < n && is_blank(line[i])) ++i;
    if (i >= n) {
      if (expect_field) fields.emplace_back();  // trailing comma: empty field
      break;
    }
    if (line[i] == ',') {
      fields.emplace_back();  // empty field before a comma
      ++i;
      expect_field = true;
      continue;
    }
    const std::size_t start = i;
    while (i < n && !is_blank(line[i]) && line[i] != ',') ++i;
    fields.push_back(line.substr(start, i - start));
    while (i < n && is_blank(line[i])) ++i;
    expect_field = false;
    if (i < n && line[i] == ',') {
      ++i;
      expect_field = true;
    }
  }
  return fields;
}

/// Whether field f is a number in strtod's syntax (finite or not).
bool is_number(const std::string& f) {
  char* end = nullptr;
  (void)std::strtod(f.c_str(), &end);
  return !f.empty() && end == f.c_str() + f.size();
}
}  // namespace

NumericTable read_numeric_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  std::vector<double> values;
  std::vector<std::string> columns;
  std::size_t cols = 0, rows = 0, line_no = 0;
  std::string line;
  while (read_text_line(in, line)) {
    ++line_no;
    std::size_t first = 0;
    while (first < line.size() && is_blank(line[first])) ++first;
    if (first == line.size() || line[first] == '#') continue;
    const auto fields = split_fields(line);
    const auto empty = [](const std::string& f) { return f.empty(); };
    if (rows == 0 && columns.empty() && std::none_of(fields.begin(), fields.end(), is_number) &&
        std::none_of(fields.begin(), fields.end(), empty)) {
      columns = fields;  // the header row
      cols = fields.size();
      continue;
    }
    if (rows == 0 && columns.empty()) cols = fields.size();
    if (fields.size() != cols) {
      throw std::runtime_error(fmt::format("{}:{}: row has {} columns, expected {} (as in the {})", path, line_no,
                                           fields.size(), cols, columns.empty() ? "first data row" : "header"));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string& f = fields[c];
      if (f.empty()) throw std::runtime_error(fmt::format("{}:{}: column {}: empty field", path, line_no, c + 1));
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(f.c_str(), &end);
      if (end != f.c_str() + f.size()) {
        throw std::runtime_error(
            fmt::format("{}:{}: column {}: '{}' is not a number", path, line_no, c + 1, printable(f)));
      }
      if (!std::isfinite(v)) {
        throw std::runtime_error(
            fmt::format("{}:{}: column {}: '{}' is not a finite number", path, line_no, c + 1, printable(f)));
      }
      values.push_back(v);
    }
    ++rows;
  }
  if (in.bad()) throw std::runtime_error(fmt::format("{}: read error", path));
  if (rows == 0) throw std::runtime_error(fmt::format("{}: no data rows", path));
  NumericTable t;
  t.path = path;
  t.columns = std::move(columns);
  t.data.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      t.data(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r * cols + c];
    }
  }
  return t;
}

}  // namespace mcnn::io
