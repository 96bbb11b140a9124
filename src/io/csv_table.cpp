#include "mcnn/io/csv_table.hpp"

#include "io/text_lines.hpp"
#include "mcnn/io/printable.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>

namespace mcnn::io {

namespace {
std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}
}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  throw std::runtime_error(fmt::format("{}: missing column '{}'", path, name));
}

CsvTable read_csv_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  CsvTable t;
  t.path = path;
  std::vector<double> values;
  std::string line;
  std::size_t line_no = 0, rows = 0;
  while (read_text_line(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    auto fields = split(line);
    if (t.names.empty()) {
      std::set<std::string> seen;
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty())
          throw std::runtime_error(fmt::format("{}:{}: column {}: empty column name", path, line_no, c + 1));
        if (!seen.insert(fields[c]).second) {
          throw std::runtime_error(
              fmt::format("{}:{}: duplicate column name '{}'", path, line_no, printable(fields[c])));
        }
      }
      t.names = std::move(fields);
      continue;
    }
    if (fields.size() != t.names.size()) {
      throw std::runtime_error(
          fmt::format("{}:{}: expected {} fields, got {}", path, line_no, t.names.size(), fields.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string& f = fields[c];
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size()) {
        throw std::runtime_error(fmt::format("{}:{}: column {} ('{}'): '{}' is not a number", path, line_no, c + 1,
                                             printable(t.names[c]), printable(f)));
      }
      if (!std::isfinite(v)) {
        throw std::runtime_error(fmt::format("{}:{}: column {} ('{}'): '{}' is not a finite number", path, line_no,
                                             c + 1, printable(t.names[c]), printable(f)));
      }
      values.push_back(v);
    }
    ++rows;
  }
  if (t.names.empty()) throw std::runtime_error(fmt::format("{}: empty file (no header)", path));
  const auto cols = t.names.size();
  t.data.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c)
      t.data(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r * cols + c];
  }
  return t;
}

}  // namespace mcnn::io
