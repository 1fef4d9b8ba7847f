"""Training data for the health estimator, as the paper's section 3.4.

Steady states of the plant over H = 0..1000 m (step 100) x Vx = 0..50 m/s (step 5) x the 64
health combinations (D_com, D_gas in {0, -0.01, -0.02, -0.03}, D_pow in {0, 0.01, 0.02, 0.03}),
each at the rotor's required power (``training.grid``, both cores). From these 7,744
states, ``n_train`` (default 2160, the paper's N) are drawn at random without replacement
(seeded) for training and ``n_test`` others for a held-out test; each drawn state gets white
noise on its measured signals (the sensor model's default levels, seeded), so a state may
appear once, noisy. The grid is cached on disk keyed by its settings and by a hash of the
engine and helicopter source code (``$TURBOSHAFT_CACHE`` or ``~/.cache/turboshaft``); nothing
of it is committed.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from turboshaft._version import __version__
from turboshaft.fileio import cache_dir, load_cache, to_stderr
from turboshaft.signals import DEFAULT_NOISE, PAPER_INPUTS
from turboshaft.training import grid as engine_grid

#: The paper's 20 measurable variables less T2, p2 and T8 (section 3.2): the PS candidates.
CANDIDATES = ("H", "Vx", "Ng", "Np", "T3", "p3", "T42", "p42", "T43", "p43", "T44", "p44", "T45", "p45",
              "T46", "p46", "p8")
#: noise of the PS candidates: the sensor model's levels by kind of signal
_CANDIDATE_NOISE = {"H": DEFAULT_NOISE["H"], "Vx": DEFAULT_NOISE["Vx"], "Ng": DEFAULT_NOISE["Ng"],
                    "Np": DEFAULT_NOISE["Np"]}


def candidate_noise(name: str) -> tuple[float, bool]:
    """(standard deviation, relative?) of the white noise on candidate ``name``."""
    if name in _CANDIDATE_NOISE:
        return _CANDIDATE_NOISE[name], False
    if name.startswith("T"):
        return DEFAULT_NOISE["T44"], False
    return DEFAULT_NOISE["p3"], True


def _source_hash() -> str:
    """Hash of the code the grid's numbers depend on (engine, thermo, helicopter, maps)."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for sub in ("engine", "thermo", "helicopter", "data/t700/maps"):
        for f in sorted((root / sub).rglob("*")):
            if f.is_file() and f.suffix in (".py", ".csv"):
                h.update(f.read_bytes())
    return h.hexdigest()[:16]


@dataclass
class GridData:
    """The steady states of the whole grid: every candidate variable and the health."""

    variables: dict[str, np.ndarray]   # name -> (7744,) truth
    health: np.ndarray                 # (7744, 3) D_com, D_gas, D_pow
    key: str


def grid_data(workers: int | None = None, progress=None, use_cache: bool = True, executor=None,
              log=None) -> GridData:
    """All 121 x 64 steady states (cached); computed on ``executor`` when given (see
    :func:`.engine_grid.solve_grid`). With ``log`` and no ``progress``, computing them shows a
    progress line with rate and time left."""
    if progress is None and log is not None:
        from turboshaft.parallel.progress import Progress

        bar: dict = {}

        def progress(i: int, n: int) -> None:
            bar.setdefault("p", Progress(n, "training grid", log=log, every=5.0, unit="flight conditions"))
            bar["p"].advance()

    settings = {"altitudes": engine_grid.ALTITUDES, "speeds": engine_grid.SPEEDS, "health": engine_grid.HEALTH_GRID,
                "version": __version__, "source": _source_hash()}
    key = hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest()[:16]
    path = cache_dir() / f"grid-{key}.npz"
    names = CANDIDATES + ("SMC", "power", "Wf")
    cached = load_cache(path, (*names, "health"), log=log or to_stderr) if use_cache else None
    if cached is not None:
        return GridData({n: cached[n] for n in names}, cached["health"], key)
    pts = engine_grid.solve_grid(workers=workers, progress=progress, executor=executor)
    failed = [p for p in pts if not p.converged]
    if failed:
        raise RuntimeError(f"{len(failed)} grid points did not converge, first: {failed[0].error}")
    variables = {n: np.array([p.state[n] for p in pts]) for n in CANDIDATES + ("SMC", "power", "Wf")}
    health = np.array([p.health for p in pts])
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, health=health, **variables)
    tmp.replace(path)
    return GridData(variables, health, key)


#: Np is 100 % in every steady state: it is scaled over 98-102 % so that its sensor noise is
#: not blown up to the full unit range
NP_RANGE = (98.0, 102.0)


def input_ranges(grid: GridData, names=PAPER_INPUTS) -> list[tuple[float, float]]:
    """The estimators' fixed input scaling: each channel's noiseless range over the grid (Np: NP_RANGE)."""
    return [NP_RANGE if n == "Np" else (float(grid.variables[n].min()), float(grid.variables[n].max())) for n in names]


@dataclass
class TrainingSet:
    X: np.ndarray            # (n, 8) noisy measurements, columns PAPER_INPUTS
    Y: np.ndarray            # (n, 3) D_com, D_gas, D_pow
    X_test: np.ndarray
    Y_test: np.ndarray
    names: tuple[str, ...]
    settings: dict


def add_noise(values: np.ndarray, names, rng: np.random.Generator, scale: float = 1.0) -> np.ndarray:
    """White noise on each column at ``scale`` times the sensor model's level."""
    out = values.copy()
    for j, n in enumerate(names):
        sd, rel = candidate_noise(n)
        out[:, j] += scale * rng.standard_normal(len(out)) * (sd * np.abs(values[:, j]) if rel else sd)
    return out


def training_set(n_train: int = 2160, n_test: int = 1000, seed: int = 0, names=PAPER_INPUTS, noise: bool = True,
                 grid: GridData | None = None, progress=None, noise_scale: float = 1.0) -> TrainingSet:
    """Draw the training and test sets from the grid (see the module docstring)."""
    grid = grid or grid_data(progress=progress)
    total = len(grid.health)
    if n_train + n_test > total:
        raise ValueError(f"asked for {n_train} + {n_test} samples from a grid of {total} states")
    rng = np.random.default_rng(seed)
    order = rng.permutation(total)
    tr, te = order[:n_train], order[n_train:n_train + n_test]
    X_all = np.column_stack([grid.variables[n] for n in names])
    X, Xt = X_all[tr], X_all[te]
    if noise:
        X, Xt = add_noise(X, names, rng, noise_scale), add_noise(Xt, names, rng)
    settings = {"n_train": n_train, "n_test": n_test, "seed": seed, "noise": noise, "noise_scale": noise_scale,
                "grid_key": grid.key,
                "names": list(names), "drawn": "uniformly without replacement from the 121 x 64 grid"}
    return TrainingSet(X, grid.health[tr], Xt, grid.health[te], tuple(names), settings)
