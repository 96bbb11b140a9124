#pragma once
/// @file
/// 1-based column selections written like "1-12" or "1,3,5-7".

#include <string>
#include <vector>

namespace mcnn::io {

/// Parses a selection into 0-based column indices, in the order written. Throws
/// std::invalid_argument naming the selection and the bad part for an empty part, a non-number,
/// a reversed range, a zero column or a column above `n_columns` (when n_columns > 0).
std::vector<int> parse_column_selection(const std::string& text, int n_columns = 0);

}  // namespace mcnn::io
