"""LWPR, the regressor of the granular layer (docs/model.md §1): Lwpr and its LwprParameters."""
from ._mcnn.learning import Lwpr, LwprParameters

__all__ = ["Lwpr", "LwprParameters"]
