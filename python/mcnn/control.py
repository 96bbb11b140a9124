"""Reference planners and the cerebellar controller (docs/model.md §4–5)."""
from ._mcnn.control import CerebellarController, Planner, planner, planner_types

__all__ = ["CerebellarController", "Planner", "planner", "planner_types"]
