#include "mcnn/io/column_selection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <string_view>

namespace mcnn::io {

namespace {
int parse_index(std::string_view part, std::string_view whole, const std::string& text, bool named) {
  int v = 0;
  const auto* end = part.data() + part.size();
  const auto [ptr, ec] = std::from_chars(part.data(), end, v);
  if (part.empty() || ec != std::errc() || ptr != end) {
    throw std::invalid_argument(fmt::format("column selection '{}': '{}' is not a column number{}", text, whole,
                                            named ? " or a name in the header" : ""));
  }
  if (v < 1)
    throw std::invalid_argument(fmt::format("column selection '{}': columns are numbered from 1 (got {})", text, v));
  return v;
}
}  // namespace

std::vector<int> parse_column_selection(const std::string& text, int n_columns, const std::vector<std::string>& names) {
  std::vector<int> out;
  std::string_view rest(text);
  if (rest.empty()) throw std::invalid_argument("column selection is empty");
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view part = rest.substr(0, comma);
    if (part.empty()) throw std::invalid_argument(fmt::format("column selection '{}': empty entry", text));
    const auto dash = part.find('-');
    const auto name = std::find(names.begin(), names.end(), part);
    const bool named = !names.empty();
    int lo, hi;
    if (name != names.end()) {
      lo = hi = static_cast<int>(name - names.begin()) + 1;
    } else if (dash == std::string_view::npos) {
      lo = hi = parse_index(part, part, text, named);
    } else {
      lo = parse_index(part.substr(0, dash), part, text, named);
      hi = parse_index(part.substr(dash + 1), part, text, named);
      if (hi < lo)
        throw std::invalid_argument(fmt::format("column selection '{}': range '{}' is reversed", text, part));
    }
    if (n_columns > 0 && hi > n_columns) {
      throw std::invalid_argument(fmt::format(
          "column selection '{}': column {} does not exist (the file has {} columns)", text, hi, n_columns));
    }
    for (int c = lo; c <= hi; ++c) out.push_back(c - 1);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return out;
}

}  // namespace mcnn::io
