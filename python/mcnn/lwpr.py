"""A drop-in for the reference LWPR library's Python module (Klanke & Vijayakumar, `lwpr`).

Scripts written for it run on mcnn by changing one import::

    from mcnn.lwpr import LWPR      # instead of: from lwpr import LWPR

LWPR(n_in, n_out) or LWPR(filename) builds a model; its settings are attributes with the reference's
names and may be changed at any time (they apply from the next update, as in the reference); update,
predict, predict_conf, predict_J, update_maxw, predict_conf_maxw, rf_center, rf_D, write_binary and
write_XML behave as the reference module's do: inputs must be float64 numpy arrays of shape (n,),
(n, 1) or (1, n) (TypeError otherwise, as in the reference), predictions use cutoff 0 by default.

Differences, each deliberate:
- Settings are checked when assigned (ValueError for w_gen = 2, a non-positive norm_in, ...); the
  reference stores any number.
- update(x, y) returns the prediction at x after the update (the reference returns the prediction it
  forms during the update; the two differ slightly while fields are still moving).
- write_binary and LWPR(filename) use mcnn's versioned, checksummed binary format (or JSON for a .json
  name), not the reference's; write_XML writes an XML document of mcnn's own layout (parameters and
  receptive fields), for reading, not for loading.
- mean_x and var_x (statistics the reference keeps of the inputs) are not kept.
"""
from __future__ import annotations

import os
import tempfile
from xml.sax.saxutils import escape

import numpy as _np

from ._mcnn import __version__ as _mcnn_version
from ._mcnn.learning import Lwpr as _Lwpr

__all__ = ["LWPR"]
__version__ = "1.2.6"  # the reference module's version this follows

_SCALARS = ("w_gen", "w_prune", "meta_rate", "penalty", "init_S2", "init_lambda", "tau_lambda", "final_lambda",
            "add_threshold")
_BOOLS = ("meta", "diag_only", "update_D")
_ARRAYS = ("init_D", "init_alpha", "norm_in", "norm_out")
_KERNELS = {"gaussian": "Gaussian", "bisquare": "BiSquare"}


def _vector(a, n: int, name: str) -> _np.ndarray:
    """The reference's rule: a float64 ndarray of shape (n,), (n, 1) or (1, n)."""
    if not isinstance(a, _np.ndarray) or a.dtype != _np.float64:
        raise TypeError(f"{name}: expected a double precision numpy array.")
    if a.shape in ((n,), (n, 1), (1, n)):
        return a.reshape(n)
    if a.ndim > 2:
        raise TypeError(f"{name}: expected a one-dimensional numpy array.")
    raise TypeError(f"{name}: invalid number of elements (expected {n}, got shape {a.shape}).")


class LWPR:
    """An LWPR model with the reference module's interface (see the module docstring)."""

    def __init__(self, *args):
        if len(args) == 1 and isinstance(args[0], (str, os.PathLike)):
            try:
                self._model = _Lwpr.load(os.fspath(args[0]))
            except OSError as e:
                raise IOError(f"LWPR file could not be read correctly: {e}") from None
        elif len(args) == 2:
            n_in, n_out = (int(a) for a in args)
            self._model = _Lwpr(n_in, n_out)
        else:
            raise TypeError("LWPR(nIn, nOut) or LWPR(filename)")

    # ---- settings -------------------------------------------------------------------------------
    def _set(self, name, value):
        p = self._model.parameters
        setattr(p, name, value)
        self._model.parameters = p  # keeps the learned fields (C++ Lwpr::set_parameters)

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        if name in _SCALARS or name in _BOOLS or name in _ARRAYS:
            return getattr(self._model.parameters, name)
        raise AttributeError(f"'LWPR' object has no attribute '{name}'")

    def __setattr__(self, name, value):
        if name.startswith("_"):
            object.__setattr__(self, name, value)
        elif name in _BOOLS:
            if not isinstance(value, bool):
                raise TypeError(f"Attribute '{name}' must be a boolean.")
            self._set(name, value)
        elif name in _SCALARS:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise TypeError(f"Attribute '{name}' must be a number.")
            self._set(name, float(value))
        elif name in _ARRAYS:
            if not isinstance(value, _np.ndarray):
                raise TypeError(f"Attribute '{name}' must be a numpy array.")
            if name == "init_D" and not _np.all(_np.linalg.eigvalsh((value + value.T) / 2) > 0):
                raise ValueError("'init_D' must be a positive definite matrix.")
            self._set(name, _np.asarray(value, dtype=float))
        elif name == "init_M":
            m = _np.asarray(value, dtype=float)
            if not _np.allclose(m, _np.triu(m)):
                raise ValueError("Attribute 'init_M' must be upper triangular.")
            self._set("init_D", m.T @ m)
        elif name == "kernel":
            k = str(value).lower()
            if k not in _KERNELS:
                raise TypeError("Attribute 'kernel' must be either 'Gaussian' or 'BiSquare'.")
            self._set("kernel", k)
        elif name in ("nIn", "nOut", "n_data", "num_rfs", "n_pruned"):
            raise AttributeError(f"attribute '{name}' is read-only")
        else:
            raise AttributeError(f"'LWPR' object has no attribute '{name}'")

    @property
    def kernel(self) -> str:
        return _KERNELS[self._model.parameters.kernel]

    @property
    def init_M(self) -> _np.ndarray:
        return _np.linalg.cholesky(self._model.parameters.init_D).T

    @property
    def nIn(self) -> int:
        return self._model.n_in

    @property
    def nOut(self) -> int:
        return self._model.n_out

    @property
    def n_data(self) -> int:
        return self._model.n_data

    @property
    def num_rfs(self) -> _np.ndarray:
        return _np.array(self._model.num_rfs(), dtype=_np.intc)

    @property
    def n_pruned(self) -> _np.ndarray:
        return _np.array(self._model.num_pruned(), dtype=_np.intc)

    # ---- learning and prediction ----------------------------------------------------------------
    def update(self, x, y) -> _np.ndarray:
        """Learns (x, y); returns the prediction at x after the update."""
        x = _vector(x, self._model.n_in, "x")
        self._model.update(x, _vector(y, self._model.n_out, "y"))
        return self._model.predict(x, 0.0)

    def update_maxw(self, x, y):
        """update(x, y) and the largest activation per output: (y_pred, max_w)."""
        x = _vector(x, self._model.n_in, "x")
        self._model.update(x, _vector(y, self._model.n_out, "y"))
        return self._model.predict_max_w(x, 0.0)

    def predict(self, x, cutoff: float = 0.0) -> _np.ndarray:
        return self._model.predict(_vector(x, self._model.n_in, "x"), cutoff)

    def predict_conf(self, x, cutoff: float = 0.0):
        """(y, conf): the prediction and its confidence bounds."""
        return self._model.predict_conf(_vector(x, self._model.n_in, "x"), cutoff)

    def predict_conf_maxw(self, x, cutoff: float = 0.0):
        """(y, conf, max_w)."""
        x = _vector(x, self._model.n_in, "x")
        y, conf = self._model.predict_conf(x, cutoff)
        return y, conf, self._model.predict_max_w(x, cutoff)[1]

    def predict_J(self, x, cutoff: float = 0.0):
        """(y, J): the prediction and the Jacobian dy/dx (nOut × nIn)."""
        return self._model.predict_J(_vector(x, self._model.n_in, "x"), cutoff)

    # ---- receptive fields -----------------------------------------------------------------------
    def _rf(self, dim: int, n: int) -> dict:
        if not 0 <= dim < self._model.n_out:
            raise TypeError("First parameter must indicate output dimension (0 <= dim < model.nOut).")
        if not 0 <= n < self._model.num_rfs()[dim]:
            raise TypeError("Second parameter must indicate receptive field (0 <= n < model.num_rf[dim]).")
        return self._model.receptive_field(dim, n)

    def rf_center(self, dim: int, n: int) -> _np.ndarray:
        return self._rf(dim, n)["center"]

    def rf_D(self, dim: int, n: int) -> _np.ndarray:
        return self._rf(dim, n)["metric"]

    # ---- files ----------------------------------------------------------------------------------
    def write_binary(self, filename) -> None:
        """Writes the model (mcnn's binary format, atomically); LWPR(filename) reads it back."""
        try:
            self._model.save(os.fspath(filename))
        except OSError as e:
            raise IOError(f"File cannot be opened for writing: {e}") from None

    def write_XML(self, filename) -> None:
        """Writes the parameters and every receptive field as XML (mcnn's layout; not loadable)."""
        p = self._model.parameters
        lines = [f'<?xml version="1.0" encoding="UTF-8"?>',
                 f'<lwpr nIn="{self.nIn}" nOut="{self.nOut}" n_data="{self.n_data}" writer="mcnn {_mcnn_version}">']
        for name in ("kernel",) + _BOOLS + _SCALARS:
            lines.append(f'  <{name}>{escape(str(getattr(p, name)))}</{name}>')
        for name in _ARRAYS:
            lines.append(f'  <{name}>{" ".join(repr(float(v)) for v in _np.ravel(getattr(p, name)))}</{name}>')
        for dim in range(self.nOut):
            lines.append(f'  <sub dim="{dim}">')
            for k in range(self._model.num_rfs()[dim]):
                rf = self._model.receptive_field(dim, k)
                lines.append(f'    <rf n_data="{rf["n_data"]!r}" trustworthy="{int(rf["trustworthy"])}" '
                             f'projections="{rf["projections"]}">')
                for key in ("center", "metric", "slope", "mean_x"):
                    lines.append(f'      <{key}>{" ".join(repr(float(v)) for v in _np.ravel(rf[key]))}</{key}>')
                lines.append(f'      <offset>{rf["offset"]!r}</offset>')
                lines.append('    </rf>')
            lines.append('  </sub>')
        lines.append('</lwpr>')
        path = os.path.realpath(os.fspath(filename))  # a symbolic link is written through to its target
        if os.path.exists(path) and not os.path.isfile(path):
            raise IOError(f"File cannot be opened for writing: '{filename}' exists and is not a regular file")
        folder = os.path.dirname(path)
        try:
            fd, tmp = tempfile.mkstemp(dir=folder, prefix=".lwpr-", suffix=".tmp")
            with os.fdopen(fd, "w") as f:
                f.write("\n".join(lines) + "\n")
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
            os.replace(tmp, path)  # atomic: the old file or the new one, never a partial one
        except OSError as e:
            raise IOError(f"File cannot be opened for writing: {e}") from None

    def __getstate__(self):
        return self._model.to_bytes()

    def __setstate__(self, state):
        object.__setattr__(self, "_model", _Lwpr.from_bytes(state))

    def __repr__(self) -> str:
        p = self._model.parameters
        tf = lambda b: "True" if b else "False"  # noqa: E731
        return ("LWPR model\n"
                f"          nIn : {self.nIn}\n"
                f"         nOut : {self.nOut}\n"
                f"       n_data : {self.n_data}\n"
                f"      penalty : {p.penalty:g}\n"
                f"      init_S2 : {p.init_S2:g}\n"
                f"      w_prune : {p.w_prune:g}\n"
                f"        w_gen : {p.w_gen:g}\n"
                f"    diag_only : {tf(p.diag_only)}\n"
                f"     update_D : {tf(p.update_D)}\n"
                f"         meta : {tf(p.meta)}\n"
                f"    meta_rate : {p.meta_rate:g}\n"
                f"  init_lambda : {p.init_lambda:g}\n"
                f" final_lambda : {p.final_lambda:g}\n"
                f"   tau_lambda : {p.tau_lambda:g}\n"
                f"add_threshold : {p.add_threshold:g}\n"
                f"       kernel : {self.kernel}\n"
                "(+ norm_in, norm_out, init_M, init_D, init_alpha, num_rfs)\n")
