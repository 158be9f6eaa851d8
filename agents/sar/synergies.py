"""SAR's representation (step 3 of ``agents/sar/agent.py``): PCA -> FastICA -> MinMaxScaler, fitted on
the play policy's best muscle activations, with its composed affine inverse; saved as plain arrays
and JSON (never a pickle), loaded with a one-line error for a bad file.
"""
from __future__ import annotations

import dataclasses
import json
import zipfile
from pathlib import Path
from typing import Any

import numpy as np


@dataclasses.dataclass
class Synergies:
    """A fitted SAR representation: scikit-learn transforms and their composed affine inverse."""

    pca: Any
    ica: Any
    scaler: Any
    matrix: np.ndarray  # (synergy_dim, n_muscles)
    offset: np.ndarray  # (n_muscles,)
    params: dict[str, Any] = dataclasses.field(default_factory=dict)

    @property
    def dim(self) -> int:
        return int(self.matrix.shape[0])

    @property
    def n_muscles(self) -> int:
        return int(self.matrix.shape[1])

    @classmethod
    def fit(cls, activations: np.ndarray, dim: int, seed: int = 0, **params) -> Synergies:
        from sklearn.decomposition import PCA, FastICA
        from sklearn.preprocessing import MinMaxScaler
        from threadpoolctl import threadpool_limits

        activations = np.asarray(activations, dtype=np.float64)
        if activations.ndim != 2 or activations.shape[0] < dim or activations.shape[1] < dim:
            raise ValueError(
                f"SAR needs at least synergy_dim={dim} samples and muscles, got activations of shape {activations.shape}"
            )
        # One BLAS thread: the fit is then a function of the data and the seed alone. With the
        # library's default (one thread per core) FastICA's iterates, and so the synergies and the
        # whole run after them, differed in the last bits between OMP_NUM_THREADS=1 and a 2-core
        # default (docs/decisions.md, "SAR's fit on one BLAS thread").
        with threadpool_limits(limits=1):
            pca = PCA(n_components=dim, random_state=seed).fit(activations)
            components = pca.transform(activations)
            ica = FastICA(random_state=seed).fit(components)
            sources = ica.transform(components)
            scaler = MinMaxScaler(feature_range=(-1, 1)).fit(sources)
        # scaler^-1: s = (a - min_) / scale_ ; ica^-1: z = s @ mixing.T + mean ; pca^-1: x = z @ components + mean
        inverse_scale = 1.0 / scaler.scale_
        ica_map = inverse_scale[:, None] * ica.mixing_.T
        matrix = ica_map @ pca.components_
        offset = ((-scaler.min_ * inverse_scale) @ ica.mixing_.T + ica.mean_) @ pca.components_ + pca.mean_
        return cls(pca, ica, scaler, matrix.astype(np.float32), offset.astype(np.float32),
                   {"dim": dim, "seed": seed, "samples": int(activations.shape[0]), **params})

    def transform(self, activations: np.ndarray) -> np.ndarray:
        """Activations -> synergy actions (the forward chain; used to check round trips)."""
        return self.scaler.transform(self.ica.transform(self.pca.transform(activations)))

    def inverse(self, synergy_action: np.ndarray) -> np.ndarray:
        return synergy_action @ self.matrix + self.offset

    # Persistence holds arrays and plain values only (never a pickle): the scikit-learn
    # transforms are rebuilt from their constructor parameters and fitted arrays.
    _ESTIMATORS = ("pca", "ica", "scaler")

    def to_state(self) -> dict[str, Any]:
        """Plain data (numpy arrays, numbers, strings) from which :meth:`from_state` rebuilds this."""
        state: dict[str, Any] = {"matrix": np.asarray(self.matrix), "offset": np.asarray(self.offset),
                                 "params": plain_params(self.params, "params")}
        for name in self._ESTIMATORS:
            estimator = getattr(self, name)
            fitted = {key: _fitted_value(value, f"{name}.{key}") for key, value in vars(estimator).items()
                      if key.endswith("_") and not key.startswith("_")}
            state[name] = {"params": plain_params(estimator.get_params(deep=False), f"{name} parameters"),
                           "fitted": fitted}
        return state

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> Synergies:
        from sklearn.decomposition import PCA, FastICA
        from sklearn.preprocessing import MinMaxScaler

        classes = {"pca": PCA, "ica": FastICA, "scaler": MinMaxScaler}  # fixed: never named by the file
        estimators = {}
        for name in cls._ESTIMATORS:
            part = state[name]
            estimator = classes[name](**plain_params(part["params"], f"{name} parameters"))
            for key, value in part["fitted"].items():
                if not (isinstance(key, str) and key.endswith("_")):
                    raise ValueError(f"synergy state: unexpected {name} attribute {key!r}")
                setattr(estimator, key, value)
            estimators[name] = estimator
        return cls(estimators["pca"], estimators["ica"], estimators["scaler"],
                   np.asarray(state["matrix"], dtype=np.float32), np.asarray(state["offset"], dtype=np.float32),
                   dict(state["params"]))

    def save(self, path: str | Path) -> None:
        """Write an ``.npz`` of arrays plus one JSON text of the plain values (no pickle)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays: dict[str, np.ndarray] = {}
        plain = _split_arrays(self.to_state(), "", arrays)
        arrays["__plain__"] = np.array(json.dumps(plain))
        with open(path, "wb") as handle:  # a handle: numpy would append .npz to a bare name
            np.savez(handle, **arrays)

    @classmethod
    def load(cls, path: str | Path) -> Synergies:
        try:
            with np.load(path, allow_pickle=False) as archive:
                arrays = {key: archive[key] for key in archive.files}
            plain = json.loads(str(arrays.pop("__plain__")))
            return cls.from_state(_join_arrays(plain, arrays))
        except (OSError, ValueError, KeyError, TypeError, zipfile.BadZipFile) as exc:
            raise ValueError(f"{path} is not a SAR synergy file written by Synergies.save "
                             f"({type(exc).__name__}: {exc}); regenerate it with agent.synergies.save(path)") from None


def plain_params(params: dict[str, Any], where: str) -> dict[str, Any]:
    out = {}
    for key, value in params.items():
        if isinstance(value, np.generic):
            value = value.item()
        if isinstance(value, (tuple, list)) and all(isinstance(v, (bool, int, float, str)) for v in value):
            value = tuple(value)  # feature_range=(-1, 1)
        elif not isinstance(value, (bool, int, float, str, type(None))):
            raise TypeError(f"{where}: {key}={value!r} is not a plain value")
        out[key] = value
    return out


def _fitted_value(value: Any, where: str) -> Any:
    if isinstance(value, np.ndarray):
        if value.dtype.hasobject:
            raise TypeError(f"{where}: an object array cannot be stored")
        return value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (bool, int, float, str, type(None))):
        return value
    raise TypeError(f"{where}: a {type(value).__name__} cannot be stored")


def _split_arrays(value: Any, where: str, arrays: dict[str, np.ndarray]) -> Any:
    """``value`` with each array replaced by ``{"__array__": key}`` and stored in ``arrays``."""
    if isinstance(value, np.ndarray):
        key = f"a{len(arrays)}"
        arrays[key] = value
        return {"__array__": key}
    if isinstance(value, dict):
        return {k: _split_arrays(v, f"{where}.{k}", arrays) for k, v in value.items()}
    return value


def _join_arrays(value: Any, arrays: dict[str, np.ndarray]) -> Any:
    if isinstance(value, dict):
        if set(value) == {"__array__"}:
            return arrays[value["__array__"]]
        return {k: _join_arrays(v, arrays) for k, v in value.items()}
    return value
