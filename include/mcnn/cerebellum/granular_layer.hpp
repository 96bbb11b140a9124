#pragma once
/// @file
/// The granular layer of a circuit (docs/model.md §2): maps the mossy fibres mf ∈ R^D to the
/// parallel-fibre signal x̂_pf ∈ R^N, learning the teaching signal online. An interface, so that any
/// regressor can serve; LWPR (lwpr_granular_layer.hpp) is the thesis's. Layers are built by name from
/// circuit and experiment files through the registry (granular_layer_registry.hpp).

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace mcnn::cerebellum {

/// Outcome of one granular step. From `rejected` on, the layer refused the tick and x̂_pf is unset.
enum class GranularStatus : std::uint8_t {
  ok,
  grew,      ///< done, and the layer's storage grew beyond what was preallocated (a heap allocation)
  rejected,  ///< the layer refused the input (e.g. out of its domain); it is unchanged
};
constexpr bool succeeded(GranularStatus s) noexcept { return s != GranularStatus::rejected; }

/// An online regressor used as granular layer. `step` is called once per tick on the control path:
/// implementations must not allocate (while within their preallocated size), lock, do I/O or throw there.
class GranularLayer {
 public:
  virtual ~GranularLayer() = default;
  /// One tick, in the order of docs/model.md §3: if `learn`, update with (mf, teach); then
  /// x_pf = prediction(mf). Inputs have the sizes the circuit validated (D, N, N) and are finite.
  virtual GranularStatus step(const Eigen::Ref<const Eigen::VectorXd>& mf,
                              const Eigen::Ref<const Eigen::VectorXd>& teach, bool learn,
                              Eigen::Ref<Eigen::VectorXd> x_pf) noexcept = 0;
  /// Number of "granule cells" (units) serving joint n: receptive fields for LWPR, features for a
  /// random-feature layer.
  virtual int units(int joint) const = 0;
  /// What a unit is called in results ("receptive_fields" for LWPR; default "units").
  virtual std::string_view unit_name() const { return "units"; }
  /// The registered type name of the layer ("lwpr", ...).
  virtual std::string_view type() const = 0;
  /// A deep copy.
  virtual std::unique_ptr<GranularLayer> clone() const = 0;
  /// The complete learned state as bytes (for saving a circuit), and its inverse. `load_bytes`
  /// throws std::runtime_error naming `where` for bad data and leaves the layer untouched then.
  virtual std::string save_bytes() const = 0;
  virtual void load_bytes(const std::string& bytes, const std::string& where) = 0;
  /// Back to the untrained state it was built in (used by a controller's reset()).
  virtual void reset() = 0;
};

}  // namespace mcnn::cerebellum
