#pragma once
// What every fuzz harness shares: the input as text, and the rule that a harness may see any
// exception derived from std::exception (a refused input) but nothing else — no crash, no sanitizer
// report, no other exception (docs: scripts/fuzz).

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

namespace mcnn::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `body`; a std::exception is an accepted refusal of the input.
template <class Body>
int refusing(Body&& body) {
  try {
    body();
  } catch (const std::exception&) {
  }
  return 0;
}

}  // namespace mcnn::fuzz
