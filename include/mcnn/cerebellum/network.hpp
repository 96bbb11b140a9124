#pragma once
/// @file
/// A Modular Cerebellar-like Neural Network (MCNN): M circuits, one per internal model (docs/model.md §3;
/// M = 2 in the tandem scheme: a forward and an inverse circuit). The control schemes decide how the
/// circuits are wired and in which order they tick; the network owns them and saves them together.

#include "mcnn/cerebellum/circuit.hpp"

#include <string>
#include <vector>

namespace mcnn::cerebellum {

class Network {
 public:
  /// One circuit per entry (each validated; std::invalid_argument names the circuit and the problem).
  /// No entries is a valid, empty network (the PID-only architecture).
  explicit Network(const std::vector<CircuitParameters>& circuits);

  int size() const noexcept { return static_cast<int>(circuits_.size()); }
  Circuit& circuit(int m) { return circuits_.at(static_cast<std::size_t>(m)); }
  const Circuit& circuit(int m) const { return circuits_.at(static_cast<std::size_t>(m)); }

  /// Saves the state of every circuit into one file, atomically.
  void save(const std::string& path) const;
  /// Restores a file written by `save` into a network of the same configuration (std::runtime_error
  /// naming the file and the circuit otherwise); on error nothing changes.
  void load_state(const std::string& path);
  /// The bytes `save` writes, and their inverse (`where` names the source in messages).
  std::string state_bytes() const;
  void load_state_bytes(const std::string& bytes, const std::string& where);
  /// Every circuit back to its untrained state (Circuit::reset).
  void reset();

 private:
  std::vector<Circuit> circuits_;
};

}  // namespace mcnn::cerebellum
