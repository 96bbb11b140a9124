#pragma once
// LWPR's structure (private header): creating a receptive field, adding a projection's initial state,
// growing the store, removing a field. docs/model.md §1. The state itself: lwpr_state.hpp.

#include "lwpr_state.hpp"

namespace mcnn::learning::detail {

/// Puts projection r of field f in its initial state (unit direction e_r, empty statistics).
void init_projection(const Field& f, int r, const LwprParameters& p);
/// Initialises slot k as a new field centred at xn, either fresh (template_k < 0: init_D,
/// init_alpha, β0 = y) or copying metric, rates, projection count and β0 of field template_k.
void init_field(LwprState& st, OutputFields& of, int k, const double* xn, double yn, int template_k);
/// Makes room for one more field in `of`; returns true if that needed an allocation.
bool ensure_room(LwprState& st, OutputFields& of);
/// Removes field k (the last field takes its slot).
void remove_field(LwprState& st, OutputFields& of, int k);

}  // namespace mcnn::learning::detail
