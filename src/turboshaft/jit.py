"""The compiled core's conventions: how a kernel is compiled, and how it reports a bad point.

**Compiled with Numba.** The engine's gas path (table look-ups, gas properties, components,
the pass and its solves) is written once as plain numeric Python functions decorated with
:func:`kernel`: ``numba.njit(cache=True)``, compiled to machine code at first call and cached
on disk beside the source (``__pycache__``), so a later process loads it in milliseconds.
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

import os

import numba

from turboshaft.errors import EnvelopeError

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
