"""Modular cerebellar circuits (docs/model.md §3): CircuitParameters, Circuit and Network.

The plasticity of every microcircuit reads and writes as attributes named as in circuit files:
``p.plasticity.io_dcn.mtp`` is the N × C array of that parameter (a copy); assigning a number sets every
microcircuit, an N × C array each one (the rules and their parameters: ``CircuitParameters.rules()``).
"""
from ._mcnn.cerebellum import Circuit, CircuitParameters, Network

__all__ = ["Circuit", "CircuitParameters", "Network"]


class _Rule:
    """The parameters of one plasticity rule of a CircuitParameters, as attributes (N × C arrays)."""

    __slots__ = ("_params", "_rule", "_fields")

    def __init__(self, params, rule, fields):
        object.__setattr__(self, "_params", params)
        object.__setattr__(self, "_rule", rule)
        object.__setattr__(self, "_fields", fields)

    def __getattr__(self, name):
        if name not in self._fields:
            raise AttributeError(f"rule {self._rule} has no parameter '{name}' ({', '.join(self._fields)})")
        return self._params.get_plasticity(self._rule, name)

    def __setattr__(self, name, value):
        if name not in self._fields:
            raise AttributeError(f"rule {self._rule} has no parameter '{name}' ({', '.join(self._fields)})")
        self._params.set_plasticity(self._rule, name, value)

    def __dir__(self):
        return list(self._fields)

    def __repr__(self):
        return f"<plasticity {self._rule}: {', '.join(self._fields)}>"


class _Plasticity:
    """The plasticity rules of a CircuitParameters by name (pf_pc, pc_dcn, mf_dcn, io_dcn)."""

    __slots__ = ("_params",)

    def __init__(self, params):
        object.__setattr__(self, "_params", params)

    def __getattr__(self, rule):
        rules = CircuitParameters.rules()
        if rule not in rules:
            raise AttributeError(f"no plasticity rule '{rule}' (rules: {', '.join(rules)})")
        return _Rule(self._params, rule, rules[rule])

    def __setattr__(self, name, value):
        raise AttributeError("set a rule's parameters: p.plasticity.io_dcn.mtp = value")

    def __dir__(self):
        return list(CircuitParameters.rules())


CircuitParameters.plasticity = property(
    _Plasticity, doc="The plasticity rules by name; p.plasticity.io_dcn.mtp is an N × C array (see the module doc).")
