#pragma once
/// @file
/// Seeds as files and the command line give them: one rule everywhere, so the same text is the same
/// seed in both and nothing is clamped or wrapped.

#include <charconv>
#include <cstdint>
#include <optional>
#include <string_view>

namespace mcnn::io {

/// The largest seed, 2⁶⁴ − 1.
inline constexpr std::uint64_t kMaxSeed = UINT64_MAX;

/// A seed written as decimal digits only (no sign, no exponent, no spaces), 0 … 2⁶⁴ − 1; nullopt for
/// anything else, including values that do not fit.
inline std::optional<std::uint64_t> parse_seed(std::string_view text) {
  if (text.empty() || text.size() > 20) return std::nullopt;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace mcnn::io
