#pragma once
/// @file
/// Result codes of the real-time LWPR calls (update, predict): errors are values, not exceptions,
/// so the hot path never throws.

#include <cstdint>

namespace mcnn::learning {

/// Outcome of `Lwpr::update` / `Lwpr::predict*`. Every code other than `ok` and `capacity_grown`
/// means the call was rejected and the model was left exactly as it was.
enum class LwprStatus : std::uint8_t {
  ok,                 ///< done, nothing allocated
  capacity_grown,     ///< done, but an output needed more receptive fields than preallocated: the store grew (heap
                      ///< allocation)
  wrong_input_size,   ///< x does not have n_in entries
  wrong_output_size,  ///< y (or an output buffer) does not have the expected size
  non_finite_input,   ///< x contains NaN or ±Inf
  non_finite_output,  ///< y contains NaN or ±Inf
};

/// True for `ok` and `capacity_grown`.
constexpr bool succeeded(LwprStatus s) noexcept { return s == LwprStatus::ok || s == LwprStatus::capacity_grown; }

/// A static, human-readable sentence for the code (never allocates).
const char* describe(LwprStatus s) noexcept;

}  // namespace mcnn::learning
