"""Modular cerebellar circuits (docs/model.md §3): CircuitParameters, Circuit and Network."""
from ._mcnn.cerebellum import Circuit, CircuitParameters, Network

__all__ = ["Circuit", "CircuitParameters", "Network"]
