#pragma once
// Reading text files line by line with every line ending in use: LF, CR LF and a lone CR (old Mac
// files, which std::getline would read as one long line).

#include <istream>
#include <string>

namespace mcnn::io {

/// The next line of `in` into `line`, without its ending; false at the end of the input.
inline bool read_text_line(std::istream& in, std::string& line) {
  line.clear();
  std::streambuf* buf = in.rdbuf();
  bool any = false;
  for (int c = buf->sbumpc(); c != std::char_traits<char>::eof(); c = buf->sbumpc()) {
    any = true;
    if (c == '\n') return true;
    if (c == '\r') {
      if (buf->sgetc() == '\n') buf->sbumpc();
      return true;
    }
    line.push_back(static_cast<char>(c));
  }
  return any;
}

}  // namespace mcnn::io
