#pragma once
/// @file
/// 1-based column selections written like "1-12" or "1,3,5-7", or by a header's names ("x1,x2,y").

#include <string>
#include <vector>

namespace mcnn::io {

/// Parses a selection into 0-based column indices, in the order written. An entry equal to one of
/// `names` (a table's header, NumericTable::columns) selects that column. Throws
/// std::invalid_argument naming the selection and the bad part for an empty part, a non-number that
/// is no name, a reversed range, a zero column or a column above `n_columns` (when n_columns > 0).
std::vector<int> parse_column_selection(const std::string& text, int n_columns = 0,
                                        const std::vector<std::string>& names = {});

}  // namespace mcnn::io
