"""Reference planners and the cerebellar controller (docs/model.md §4–5)."""
from ._mcnn.control import CerebellarController, Planner, circuit_parameters, planner, planner_types

__all__ = ["CerebellarController", "Planner", "circuit_parameters", "planner", "planner_types"]


def _restore_planner(cls, joints, period, state):
    """Rebuilds a pickled Python Planner from its class, joints, period and __dict__ (without calling
    the subclass's __init__, as pickle does for plain Python objects)."""
    obj = cls.__new__(cls)
    Planner.__init__(obj, joints, period)
    obj.__dict__.update(state)
    return obj
