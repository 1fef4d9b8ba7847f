"""The compiled core's conventions: how a kernel is compiled, and how it reports a bad point.

**Compiled with Numba.** The engine's gas path (table look-ups, gas properties, components,
the pass and its solves) is written once as plain numeric Python functions decorated with
:func:`kernel`: ``numba.njit(cache=True)``, compiled to machine code at first call and cached
on disk, so a later process loads it in milliseconds.

**The cache** (:class:`CoreCacheLocator`) lives in the project's cache folder
(``$NUMBA_CACHE_DIR``, else ``$TURBOSHAFT_CACHE/numba``, else ``~/.cache/turboshaft/numba``),
under the hash of every source a kernel can call (:data:`SOURCES`, of :data:`CORE_SOURCES`),
and each kernel's entry is stamped with it. Two things follow: a change to any of them
recompiles every kernel (Numba's own stamp is its file's alone, so a kernel that inlined an
edited callee from another module would stay stale), and another clone of the same sources (a
fresh CI checkout) finds the kernels compiled.

The same source runs interpreted when compilation is off — ``NUMBA_DISABLE_JIT=1`` in the
environment, Numba's own switch — and gives the same numbers (tests run the engine's tests that
way): there is no second implementation to keep in step. Numba was chosen by measurement
against JAX and CasADi (``docs/design/compiled-core.md``): a pass is branchy scalar code with
table searches, where Numba's compiled call from Python costs a fraction of a microsecond.

**Kernels do not raise.** A compiled kernel cannot build this project's typed, explained
errors, so it returns a status code (:data:`OK` or one of the codes below) beside its
result, and the Python interface on top raises :class:`~turboshaft.errors.EnvelopeError`
with the message :func:`envelope_error` builds for that code and the inputs it was given.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba
from numba.core import caching

from turboshaft.errors import EnvelopeError
from turboshaft.fileio import cache_dir

#: the package's folder, and the sources a kernel can call (and their hash: the cache's key)
PACKAGE = Path(__file__).resolve().parent
CORE_SOURCES = ("jit.py", "engine", "thermo", "helicopter", "sensors.py", "sensor_validation.py",
                "estimation/filter_kernels.py")


def _sources_hash() -> str:
    h = hashlib.sha256()
    for name in CORE_SOURCES:
        p = PACKAGE / name
        for f in [p] if p.is_file() else sorted(p.glob("*.py")):
            h.update(f.relative_to(PACKAGE).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:20]


SOURCES = _sources_hash()


def cache_root() -> Path:
    """Where the compiled kernels are kept (see the module's doc)."""
    env = os.environ.get("NUMBA_CACHE_DIR")
    return Path(env) if env else cache_dir() / "numba"


class CoreCacheLocator(caching._CacheLocator):
    """Numba's cache locator for this package's kernels: the cache folder and stamp of the
    module's doc; None (Numba's own locators then) for a function outside the package or where
    the folder cannot be written."""

    def __init__(self, py_func, py_file):
        self._lineno = py_func.__code__.co_firstlineno
        sub = Path(py_file).resolve().parent.relative_to(PACKAGE)
        self._cache_path = str(cache_root() / SOURCES / sub)

    def get_cache_path(self):
        return self._cache_path

    def get_source_stamp(self):
        return SOURCES

    def get_disambiguator(self):
        return str(self._lineno)

    @classmethod
    def from_function(cls, py_func, py_file):
        try:
            Path(py_file).resolve().relative_to(PACKAGE)
        except ValueError:
            return None
        self = cls(py_func, py_file)
        try:
            self.ensure_cache_path()
        except OSError:
            return None
        return self


if CoreCacheLocator not in caching.CacheImpl._locator_classes:
    caching.CacheImpl._locator_classes.insert(0, CoreCacheLocator)

#: the compiled core is on unless Numba's own switch turns it off (the source then runs as Python)
COMPILED = os.environ.get("NUMBA_DISABLE_JIT", "0") in ("", "0")


def kernel(fn):
    """Compile ``fn`` with ``numba.njit(cache=True)`` (interpreted under ``NUMBA_DISABLE_JIT=1``)."""
    return numba.njit(cache=True, nogil=True)(fn)


# --- status codes a kernel returns (0: the point is valid) ----------------------------------
OK = 0
GAS_RANGE = 1          # a gas temperature or fuel-air ratio outside the property range
GAS_INVERSION = 2      # no temperature in the range has the enthalpy asked for
COMBUSTOR_FLOW = 3     # no air left for the combustor
FUEL_AIR = 4           # fuel-air ratio beyond stoichiometric (or negative)
COMBUSTOR_LOSS = 5     # the combustor's pressure loss exceeds its inlet pressure
REVERSE_FLOW = 6       # the power turbine at Ps9/P45 >= 1: no forward flow
TRIAL_POINT = 7        # an unphysical trial point of the matching unknowns
HEAT_SINK = 8          # the heat sink at a non-positive flow or temperature

MESSAGES = {
    GAS_RANGE: "a gas temperature or fuel-air ratio left the property range (200-2200 K, lean products)",
    GAS_INVERSION: "no gas temperature in 200-2200 K has the enthalpy reached",
    COMBUSTOR_FLOW: "the combustor air flow is not positive",
    FUEL_AIR: "the fuel-air ratio is outside 0-stoichiometric",
    COMBUSTOR_LOSS: "the combustor pressure loss exceeds its inlet pressure",
    REVERSE_FLOW: "the power turbine is at Ps9/P45 >= 1: no forward flow",
    TRIAL_POINT: "an unphysical trial point (needs Ps3/P2 > 1, 0 < P44/P41 < 1, Wf > 0, NGc > 0)",
    HEAT_SINK: "the heat sink needs a positive turbine flow and gas temperature",
}


def envelope_error(code: int, where: str) -> EnvelopeError:
    """The error a kernel's status ``code`` stands for, at ``where`` (what was being computed,
    with its inputs)."""
    return EnvelopeError(f"{where}: {MESSAGES.get(int(code), f'status {int(code)}')}")
