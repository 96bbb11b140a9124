#pragma once
/// @file
/// Reading numeric text tables (whitespace- or comma-separated, one sample per row), with errors
/// that name the file, the line and the column.

#include <Eigen/Core>

#include <string>
#include <vector>

namespace mcnn::io {

/// A rectangular table of finite doubles read from a text file. `data` is rows × cols.
struct NumericTable {
  Eigen::MatrixXd data;
  std::string path;                  ///< where it came from, for messages
  std::vector<std::string> columns;  ///< the header row's names; empty without one
};

/// Reads `path`. Fields are separated by spaces, tabs or commas (runs of blanks count as one; a
/// comma between blanks is one separator). Empty lines and lines starting with '#' are skipped.
/// A first row none of whose fields is a number or empty (`x1,x2,y`, as spreadsheets and pandas write) is the
/// header: its names go to `columns`, and the data rows must have as many fields.
/// Throws std::runtime_error "FILE:LINE: column C: ..." for a non-numeric or non-finite field or a
/// row whose column count differs from the first row's; "FILE: no data rows" for an empty file.
NumericTable read_numeric_table(const std::string& path);

}  // namespace mcnn::io
