"""Model files: a versioned, pickle-free format for every estimator of this package.

Layout (format ``turboshaft-model``, version 2)
-----------------------------------------------
One ``.npz`` archive (a zip of ``.npy`` arrays, read with ``allow_pickle=False``):

* ``metadata`` — UTF-8 JSON as a uint8 array:
  ``format``, ``format_version``, ``library_version``, ``estimator`` (class name),
  ``params`` (the hyperparameters, as ``get_params()``), ``input_names``, ``input_units``,
  ``output_names``, ``output_units``, ``scaling`` (input/output method), ``training_envelope``
  (each input's training min and max), ``extra`` (free-form facts of the caller, e.g. how the
  training data were made), and ``arrays``: for every other member its ``shape``, ``dtype``
  and ``sha256`` of its bytes.
* ``metadata_sha256`` — the SHA-256 of the metadata's bytes (hex, as a uint8 array): with the
  arrays' checksums in the metadata, every byte that decides what the model computes is under a
  checksum (version 1 had none over the metadata: an edited kernel width or two swapped input
  names loaded and ran).
* the learned arrays, all float64 or int64: ``x_offset``, ``x_scale``, ``y_offset``,
  ``y_scale``, ``input_min``, ``input_max``, and the estimator's own (``support_vectors``,
  ``dual_coef``, ``intercept``, ``support_indices``, ...).

:func:`load_model` checks the format and version, that every listed array is present with
the listed shape and dtype and checksum, the metadata's own checksum, that no array holds NaN or inf, and that shapes
agree with the names; anything else raises :class:`~turboshaft.errors.ModelFileError`.
"""

from __future__ import annotations

import hashlib
import json
import zipfile
from pathlib import Path

import numpy as np

from turboshaft._version import __version__
from turboshaft.errors import ModelFileError
from turboshaft.fileio import regular_file

FORMAT = "turboshaft-model"
FORMAT_VERSION = 2
#: the member holding the metadata's checksum
META_SUM = "metadata_sha256"
_ALLOWED_DTYPES = ("float64", "int64")
#: Bounds checked before anything is decompressed or allocated: a model file is a few hundred
#: KiB; these refuse a crafted one that claims (or inflates to) gigabytes
MAX_MEMBERS = 64
MAX_MEMBER_BYTES = 256 * 2**20
MAX_TOTAL_BYTES = 512 * 2**20
MAX_METADATA_BYTES = 2**20


def _sha256(a: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()


#: Estimator classes a model file may name, by class name. Each estimator module registers its
#: classes when it is imported (importing ``turboshaft.learning``, which every import of this
#: module does first, imports them all), so this module imports none of them: no cycle.
_CLASSES: dict[str, type] = {}


def register_estimator(cls: type) -> type:
    """Make ``cls`` loadable from model files (usable as a class decorator)."""
    _CLASSES[cls.__name__] = cls
    return cls


def _estimator_classes() -> dict[str, type]:
    return dict(_CLASSES)


def _jsonable(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    return value


def save_model(model, path: str | Path, extra: dict | None = None) -> Path:
    """Write a fitted estimator to ``path`` (``.npz`` is appended if missing)."""
    model._check_fitted()
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_name(path.name + ".npz")
    arrays = {
        "x_offset": model.x_scaler_.offset, "x_scale": model.x_scaler_.scale,
        "y_offset": model.y_scaler_.offset, "y_scale": model.y_scaler_.scale,
        "input_min": model.input_min_, "input_max": model.input_max_,
    }
    arrays.update(model._model_arrays())
    arrays = {k: np.ascontiguousarray(v) for k, v in arrays.items()}
    for k, v in arrays.items():
        if v.dtype.name not in _ALLOWED_DTYPES:
            arrays[k] = v.astype(np.float64 if v.dtype.kind == "f" else np.int64)
    meta = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "library_version": __version__,
        "estimator": type(model).__name__,
        "params": _jsonable(model.get_params()),
        "input_names": list(model.input_names_), "input_units": list(model.input_units_),
        "output_names": list(model.output_names_), "output_units": list(model.output_units_),
        "y_was_1d": bool(getattr(model, "_y_was_1d", False)),
        "scaling": {"input": model.x_scaler_.method, "output": model.y_scaler_.method},
        "training_envelope": {
            name: [float(lo), float(hi)]
            for name, lo, hi in zip(model.input_names_, model.input_min_, model.input_max_)
        },
        "extra": _jsonable(extra or {}),
        "arrays": {k: {"shape": list(v.shape), "dtype": v.dtype.name, "sha256": _sha256(v)} for k, v in arrays.items()},
    }
    blob, digest = signed_metadata(meta)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        np.savez_compressed(f, metadata=blob, **{META_SUM: digest}, **arrays)
    tmp.replace(path)  # never leave a half-written model under the real name
    return path


def signed_metadata(meta: dict) -> tuple[np.ndarray, np.ndarray]:
    """The metadata as the file stores it (UTF-8 JSON as uint8) and its checksum member."""
    raw = json.dumps(meta, indent=1, sort_keys=True).encode("utf-8")
    return (np.frombuffer(raw, dtype=np.uint8),
            np.frombuffer(hashlib.sha256(raw).hexdigest().encode("ascii"), dtype=np.uint8))


def read_metadata(path: str | Path) -> dict:
    """The JSON metadata of a model file, after the format and version checks."""
    meta, _ = _read(Path(path))
    return meta


def _check_sizes(path: Path) -> None:
    """Member count, declared sizes and every array header's shape, before any data is read."""
    from numpy.lib import format as npy

    with zipfile.ZipFile(path) as zf:
        infos = zf.infolist()
        if len(infos) > MAX_MEMBERS:
            raise ModelFileError(f"{path}: {len(infos)} members (a model file has at most {MAX_MEMBERS})")
        total = 0
        for info in infos:
            total += info.file_size
            if info.file_size > MAX_MEMBER_BYTES or total > MAX_TOTAL_BYTES:
                raise ModelFileError(f"{path}: member {info.filename} would inflate to {info.file_size} bytes "
                                     f"(limit {MAX_MEMBER_BYTES} per member, {MAX_TOTAL_BYTES} in all)")
            with zf.open(info) as f:
                version = npy.read_magic(f)
                reader = {(1, 0): npy.read_array_header_1_0, (2, 0): npy.read_array_header_2_0}.get(version)
                if reader is None:
                    raise ModelFileError(f"{path}: member {info.filename} has .npy version {version}")
                shape, _fortran, dtype = reader(f, max_header_size=10000)
                need = int(np.prod(shape, dtype=np.float64)) * dtype.itemsize
                if need > info.file_size:
                    raise ModelFileError(f"{path}: member {info.filename} claims shape {shape} ({need} bytes) in "
                                         f"{info.file_size} bytes")
                if info.filename == "metadata.npy" and need > MAX_METADATA_BYTES:
                    raise ModelFileError(f"{path}: metadata of {need} bytes (limit {MAX_METADATA_BYTES})")


def _read(path: Path) -> tuple[dict, dict[str, np.ndarray]]:
    import zlib

    if not path.exists():
        raise ModelFileError(f"{path}: no such model file")
    try:
        regular_file(path, "a model file")
    except ValueError as exc:
        raise ModelFileError(f"{path}: {exc}") from None
    try:
        _check_sizes(path)
        with np.load(path, allow_pickle=False) as z:
            members = {k: z[k] for k in z.files}
    except ModelFileError:
        raise
    except (zipfile.BadZipFile, zlib.error, EOFError, OSError, ValueError, KeyError, MemoryError,
            AttributeError, TypeError, IndexError) as exc:
        raise ModelFileError(f"{path}: not a readable model file (damaged or truncated?): "
                             f"{type(exc).__name__}: {exc}") from None
    if "metadata" not in members:
        raise ModelFileError(f"{path}: has no 'metadata' member; not a {FORMAT} file")
    raw = members.pop("metadata").tobytes()
    digest = members.pop(META_SUM, None)
    try:
        meta = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise ModelFileError(f"{path}: metadata is not valid JSON: {type(exc).__name__}: {exc}") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise ModelFileError(f"{path}: format is {meta.get('format') if isinstance(meta, dict) else None!r}, expected {FORMAT!r}")
    if meta.get("format_version") != FORMAT_VERSION:
        raise ModelFileError(
            f"{path}: format version {meta.get('format_version')!r} is not supported "
            f"(this turboshaft {__version__} reads version {FORMAT_VERSION}; train the model again)"
        )
    if digest is None or digest.dtype != np.uint8 or digest.tobytes() != hashlib.sha256(raw).hexdigest().encode():
        raise ModelFileError(f"{path}: its metadata fails its checksum (the file was altered or damaged)"
                             if digest is not None else f"{path}: its metadata has no checksum ({META_SUM})")
    listed = meta.get("arrays")
    if not isinstance(listed, dict):
        raise ModelFileError(f"{path}: metadata lists no arrays")
    for name, spec in listed.items():
        if name not in members:
            raise ModelFileError(f"{path}: array {name!r} listed in the metadata is missing")
        a = members[name]
        if a.dtype.name != spec.get("dtype") or a.dtype.name not in _ALLOWED_DTYPES:
            raise ModelFileError(f"{path}: array {name!r} has dtype {a.dtype.name}, expected {spec.get('dtype')}")
        if list(a.shape) != spec.get("shape"):
            raise ModelFileError(f"{path}: array {name!r} has shape {list(a.shape)}, expected {spec.get('shape')}")
        if _sha256(a) != spec.get("sha256"):
            raise ModelFileError(f"{path}: array {name!r} fails its checksum (the file was altered or damaged)")
        if a.dtype.kind == "f" and not np.isfinite(a).all():
            raise ModelFileError(f"{path}: array {name!r} holds {int((~np.isfinite(a)).sum())} non-finite values")
    extra = set(members) - set(listed)
    if extra:
        raise ModelFileError(f"{path}: unexpected members {sorted(extra)}")
    return meta, members


def load_model(path: str | Path, expected: type | str | None = None):
    """Read a model written by :func:`save_model` and return the fitted estimator.

    ``expected`` (a class or class name) refuses a file holding another estimator.
    """
    from turboshaft.learning.scaling import AffineScaler

    path = Path(path)
    meta, arrays = _read(path)
    classes = _estimator_classes()
    name = meta.get("estimator")
    if name not in classes:
        raise ModelFileError(f"{path}: unknown estimator {name!r}; known: {sorted(classes)}")
    if expected is not None:
        want = expected if isinstance(expected, str) else expected.__name__
        if name != want:
            raise ModelFileError(f"{path}: holds a {name}, expected a {want}")
    cls = classes[name]
    try:
        if not isinstance(meta["params"], dict):
            raise ModelFileError(f"{path}: params must be a mapping, got {type(meta['params']).__name__}")
        model = cls(**meta["params"])
        validate = getattr(model, "_validate_params", None)
        if validate is not None:          # the estimator's own checks, the ones fit applies
            validate()
        d, m = len(meta["input_names"]), len(meta["output_names"])
        for key, size in (("x_offset", d), ("x_scale", d), ("input_min", d), ("input_max", d),
                          ("y_offset", m), ("y_scale", m)):
            if arrays[key].shape != (size,):
                raise ModelFileError(f"{path}: {key} has shape {arrays[key].shape}, expected ({size},) from the names")
        if not (arrays["x_scale"] > 0).all() or not (arrays["y_scale"] > 0).all():
            raise ModelFileError(f"{path}: scaling factors must be positive")
        model.n_features_in_, model.n_outputs_ = d, m
        model.input_names_, model.output_names_ = list(meta["input_names"]), list(meta["output_names"])
        model.input_units_, model.output_units_ = list(meta["input_units"]), list(meta["output_units"])
        model.input_min_, model.input_max_ = arrays["input_min"], arrays["input_max"]
        model._y_was_1d = bool(meta.get("y_was_1d", False))
        xs = AffineScaler(arrays["x_offset"], arrays["x_scale"], meta["scaling"]["input"])
        ys = AffineScaler(arrays["y_offset"], arrays["y_scale"], meta["scaling"]["output"])
        model._load_arrays(arrays, xs, ys, path)
    except ModelFileError:
        raise
    except (KeyError, TypeError, ValueError, IndexError, AttributeError, ZeroDivisionError) as exc:
        raise ModelFileError(f"{path}: inconsistent model file: {type(exc).__name__}: {exc}") from exc
    model.metadata_ = meta
    return model
