"""The regressors of the granular layer: LWPR (docs/model.md §1), Lwpr and its LwprParameters, and
random-feature RLS (§2.3), RffRls and its RffRlsParameters."""
from ._mcnn.learning import Lwpr, LwprParameters, RffRls, RffRlsParameters

__all__ = ["Lwpr", "LwprParameters", "RffRls", "RffRlsParameters"]
