#pragma once
/// @file
/// Comma-separated numeric tables with a header row of column names; errors name the file, the line
/// and the column (by number and name).

#include <Eigen/Core>

#include <string>
#include <vector>

namespace mcnn::io {

/// rows × columns of finite doubles, with the column names of the header.
struct CsvTable {
  std::vector<std::string> names;
  Eigen::MatrixXd data;
  std::string path;

  /// Index of the column called `name`; throws std::runtime_error "FILE: missing column 'name'".
  int column(const std::string& name) const;
};

/// Reads a CSV file whose first non-empty line is the header. Throws std::runtime_error
/// "FILE:LINE: column C ('name'): '...' is not a number" (or "is not a finite number", "expected N
/// fields, got M", "duplicate column name").
CsvTable read_csv_table(const std::string& path);

}  // namespace mcnn::io
