#pragma once
/// @file
/// One Modular Cerebellar Circuit (MCC, docs/model.md §3): a granular layer and N unit learning machines,
/// each with C canonical microcircuits and one deep-cerebellar-nuclei output.
///
/// One tick (docs/model.md §3), for mossy fibres mf ∈ R^D, teaching signal x_teach ∈ R^N and errors
/// e ∈ R^{N×C}: (1) the granular layer learns (mf → x_teach) and predicts x̂_pf = G(mf); (2) for each
/// joint n and each channel c in order: io = Nsym(e[n][c]); w_pfpc += ΔPF–PC(io); x_pc = w_pfpc x̂_pf[n];
/// p = Nsym(x_pc); d = Nsym(x_dcn[n](k−1)); w_pcdcn += ΔPC–DCN(p, d); x_pcdcn = w_pcdcn p;
/// w_mfdcn += ΔMF–DCN(p); x_mfdcn = w_mfdcn x_teach[n]; w_iodcn += ΔIO–DCN(io); x_iodcn = w_iodcn io;
/// (3) x_dcn[n] = k(−k(Σ_c x_pcdcn) + k(Σ_c x_mfdcn) + k(Σ_c x_iodcn)) (or the plain sum), and the
/// output is output_gain[n] · x_dcn[n].
///
/// Real-time contract: `tick` allocates nothing (while the LWPR stays within its capacity), takes no
/// lock, does no I/O and does not throw; invalid input is rejected with a status and changes nothing.

#include "mcnn/cerebellum/circuit_parameters.hpp"
#include "mcnn/cerebellum/circuit_state.hpp"
#include "mcnn/cerebellum/granular_layer.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>

namespace mcnn::cerebellum {

/// Outcome of `Circuit::tick`. Codes from wrong_mossy_size on mean the tick was rejected.
enum class CircuitStatus : std::uint8_t {
  ok,
  granular_capacity_grown,  ///< done; the LWPR store grew beyond its preallocated capacity (allocation)
  wrong_mossy_size,         ///< mf does not have D entries
  wrong_teach_size,         ///< x_teach does not have N entries
  wrong_error_size,         ///< the error matrix is not N × C
  wrong_output_size,        ///< the output vector does not have N entries
  missing_granular_signal,  ///< an external granular layer needs x̂_pf (N entries) every tick
  non_finite_input,         ///< NaN or Inf in mf, x_teach, the errors or x̂_pf
  granular_rejected,        ///< the granular layer rejected the tick
};

constexpr bool succeeded(CircuitStatus s) noexcept {
  return s == CircuitStatus::ok || s == CircuitStatus::granular_capacity_grown;
}
/// A static sentence for the code.
const char* describe(CircuitStatus s) noexcept;

/// An MCC: immutable `CircuitParameters`, preallocated `CircuitState`, and its granular layer.
class Circuit {
 public:
  /// Validates `params` (std::invalid_argument naming the problem) and allocates everything. The
  /// granular layer is the registered layer params.granular names (LWPR: built from params.lwpr),
  /// or none for kExternalGranular.
  explicit Circuit(CircuitParameters params);
  /// A circuit whose granular layer is the caller's own regressor, called every tick; params.granular
  /// becomes the layer's type() (and params.lwpr its parameters for an LWPR layer).
  Circuit(CircuitParameters params, std::unique_ptr<GranularLayer> layer);
  Circuit(const Circuit& other);
  Circuit& operator=(const Circuit& other);
  Circuit(Circuit&&) noexcept = default;
  Circuit& operator=(Circuit&&) noexcept = default;
  ~Circuit() = default;

  /// One tick with the granular layer inside the circuit (see the file comment). `output` gets the
  /// N outputs (output_gain ⊙ x_dcn).
  [[nodiscard]] CircuitStatus tick(const Eigen::Ref<const Eigen::VectorXd>& mf,
                                   const Eigen::Ref<const Eigen::VectorXd>& teach,
                                   const Eigen::Ref<const Eigen::MatrixXd>& errors,
                                   Eigen::Ref<Eigen::VectorXd> output) noexcept;
  /// One tick with the granular prediction x̂_pf given from outside (kExternalGranular).
  [[nodiscard]] CircuitStatus tick(const Eigen::Ref<const Eigen::VectorXd>& mf,
                                   const Eigen::Ref<const Eigen::VectorXd>& teach,
                                   const Eigen::Ref<const Eigen::MatrixXd>& errors,
                                   const Eigen::Ref<const Eigen::VectorXd>& x_pf,
                                   Eigen::Ref<Eigen::VectorXd> output) noexcept;

  /// Back to the state after construction: weights and signals zero, the granular layer untrained,
  /// learning open. Not real-time (the granular layer may reallocate).
  void reset();

  /// Run-time learning gate, ANDed with learn_granular / learn_synapses (a controller opens it at its
  /// learning start time and closes it at its stop time). Open after construction. Real-time safe.
  void set_learning(bool enabled) noexcept { learning_enabled_ = enabled; }
  bool learning() const noexcept { return learning_enabled_; }

  const CircuitParameters& parameters() const noexcept { return params_; }
  /// Weights and the signals of the last tick.
  const CircuitState& state() const noexcept { return state_; }
  /// The granular layer, or nullptr for an external one.
  const GranularLayer* granular_layer() const noexcept { return layer_.get(); }

  /// Writes configuration, weights, previous DCN outputs, tick count and the granular layer's state
  /// atomically to `path` (binary, versioned, checksummed). Not for the control loop.
  void save(const std::string& path) const;
  /// Restores a state written by `save`. The file's configuration must equal this circuit's
  /// (std::runtime_error naming the file and the first differing key otherwise); on any error the
  /// circuit is left untouched. After loading, ticking continues exactly as the saved circuit would have.
  void load_state(const std::string& path);
  /// The bytes `save` writes, and their inverse (`where` names the source in messages).
  std::string state_bytes() const;
  void load_state_bytes(const std::string& bytes, const std::string& where);

 private:
  CircuitStatus run(const Eigen::Ref<const Eigen::VectorXd>& mf, const Eigen::Ref<const Eigen::VectorXd>& teach,
                    const Eigen::Ref<const Eigen::MatrixXd>& errors, const Eigen::VectorXd* x_pf_external,
                    Eigen::Ref<Eigen::VectorXd> output) noexcept;
  /// Joint n's nuclear-weight bounds (JointParameters::mf_dcn_loop_gain_max, pc_dcn_gain_max,
  /// io_dcn_nonnegative), applied after the joint's microcircuits have learned.
  void bound_nuclear_weights(const JointParameters& jp, int n) noexcept;

  CircuitParameters params_;
  CircuitState state_;
  std::unique_ptr<GranularLayer> layer_;
  Eigen::VectorXd x_pf_external_;  // preallocated copy of an external x̂_pf
  bool learning_enabled_ = true;
};

}  // namespace mcnn::cerebellum
