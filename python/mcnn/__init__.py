"""mcnn: Modular Cerebellar-like Neural Networks for adaptive robot control.

The C++ library from Python. The submodules mirror its layers:

- mcnn.learning     LWPR (Lwpr, LwprParameters)
- mcnn.cerebellum   circuits (CircuitParameters, Circuit, Network)
- mcnn.control      planners and the CerebellarController
- mcnn.plants       simulated plants (analytic and MuJoCo)
- mcnn.experiments  run_experiment and a Gymnasium-style Environment
- mcnn.lwpr         a drop-in for the reference library's `lwpr` module (class LWPR)

Errors from C++ arrive as Python exceptions with the C++ message: ValueError for bad values
(mcnn.ConfigError, a ValueError, for configurations: it names the file, line and key), OSError for
files and saved states that cannot be read or written.
"""
from . import _mcnn
from ._mcnn import ConfigError, __version__
from . import learning, cerebellum, control, plants, experiments

__all__ = ["ConfigError", "__version__", "learning", "cerebellum", "control", "plants", "experiments", "lwpr"]


def __getattr__(name):
    # mcnn.lwpr is imported on first use (it is a compatibility layer, not part of the core API)
    if name == "lwpr":
        from . import lwpr
        return lwpr
    raise AttributeError(f"module 'mcnn' has no attribute {name!r}")
