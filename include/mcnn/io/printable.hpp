#pragma once
/// @file
/// Text from files shown in messages: control bytes are escaped, so that a message never sends raw
/// terminal controls (or a NUL) to the user's screen.

#include <string>
#include <string_view>

namespace mcnn::io {

/// `text` with every byte below 0x20 except tab and newline (so ESC, CR, BEL, NUL) and 0x7f written as
/// \xNN; other bytes unchanged.
inline std::string printable(std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t' && c != '\n') || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace mcnn::io
