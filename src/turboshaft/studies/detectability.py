"""What the channels allow: which sensor biases are detectable and which isolable, at the
operating points of real flight (issue 35: measured before a detector is chosen).

At each point — a coupled trim of the helicopter (altitude, speed, gross mass, day) — the
onboard model's sensitivities give the parity space of its residuals
(:class:`turboshaft.estimation.parity.ParitySpace`: what no health and no day explains). For a
bias of ``SIGMA`` standard deviations of each channel's own noise:

- ``parity`` [sigma per frame]: the size of what it leaves in the parity space. Over a window of
  n quasi-steady frames the detector's statistic grows as n parity^2 (a chi-square of
  :attr:`ParitySpace.dim` degrees of freedom without a fault);
- ``health``: what it does to a least-squares estimate of the health and the day (the part of
  the bias the unknowns absorb), the largest of the three deteriorations [1] — above the
  estimate's own noise it matters; below, it need not be found;
- ``confused_with``, ``cos``: the channel whose parity direction lies closest (|cos| of the angle
  between them; 1: the two cannot be told apart at this point, whatever the detector).

``with_fuel`` adds the contract's metered fuel flow (Wf, 0.5 % of reading: the sensor
validation's seventh residual) as a residual and as a faulted channel: one more parity dimension.
Without it (``with_fuel`` False) the gas path alone, as before Wf joined the contract. ``extra``
adds what-if channels the contract does not have (an engine-state attribute and its noise as a
fraction of the reading, e.g. ``{"torque": 0.005}``): what a sensor would buy before it is fitted.
"""

from __future__ import annotations

import itertools

import numpy as np

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.estimation.parity import CH, SPEEDS, ParitySpace, residual_covariance, sensitivities
from turboshaft.plant import coupled_trim
from turboshaft.signals import DEFAULT_NOISE, ESTIMATED, RELATIVE

#: the bias studied, in standard deviations of each channel's noise
SIGMA = 5.0
#: the channels whose bias is studied: the residual channels and the speeds the model is solved at
FAULTED = (*CH, *SPEEDS)
#: the operating points: (name, altitude [m], speed [m/s], gross mass [kg], ISA deviation [K])
POINTS = (("hover SL", 0.0, 0.0, 6356.0, 0.0), ("level 300 m 25 m/s", 300.0, 25.0, 6356.0, 0.0),
          ("cruise 1000 m 50 m/s", 1000.0, 50.0, 6356.0, 0.0), ("heavy hot hover", 500.0, 0.0, 8000.0, 20.0),
          ("light cold 40 m/s", 200.0, 40.0, 5200.0, -15.0))


def _bias_ln(channel: str, y: dict, noise: dict = DEFAULT_NOISE) -> float:
    """SIGMA standard deviations of ``channel``'s noise in the residuals' units: ln for a residual
    channel, % for a speed."""
    sd = noise[channel]
    if channel in SPEEDS:
        return SIGMA * sd
    return SIGMA * (sd if channel in RELATIVE or channel not in DEFAULT_NOISE else sd / y[channel])


def point_table(altitude: float, speed: float, mass: float, delta_T: float, with_fuel: bool = False,
                extra: dict[str, float] | None = None) -> dict:
    """The study at one operating point: per faulted channel, its parity size, its effect on the
    health and its closest confuser (see the module)."""
    state, _ = coupled_trim(altitude, speed, mass=mass, delta_T=delta_T)
    extra = dict(extra or {})
    added = (*(("Wf",) if with_fuel else ()), *extra)
    channels, faulted = (*CH, *added), (*FAULTED, *added)
    noise = {**DEFAULT_NOISE, **extra}
    sens = sensitivities(TurboshaftEngine(), FlightCondition(altitude, speed, delta_T), state.Ng, state.Np,
                         channels=channels)
    cov = residual_covariance(sens.y, sens.J_op, noise, channels, relative=(*RELATIVE, *extra))
    ps = ParitySpace(sens.J, cov, sens.J_op, channels)
    W = np.linalg.inv(cov)
    G = np.linalg.solve(sens.J.T @ W @ sens.J, sens.J.T @ W)
    y = dict(zip(channels, sens.y))
    dirs = {c: ps.direction(c) for c in faulted}
    out = {"Ng": state.Ng, "dim": ps.dim, "channels": {}}
    for c in faulted:
        b = _bias_ln(c, y, noise)
        v = dirs[c]
        cos = {o: abs(float(v @ dirs[o])) / (np.linalg.norm(v) * np.linalg.norm(dirs[o]) + 1e-300)
               for o in faulted if o != c}
        near = max(cos, key=cos.get)
        moved = G @ (ps.column(c) * b)
        out["channels"][c] = {"parity": float(np.linalg.norm(v) * abs(b)),
                              "health": float(np.max(np.abs(moved[:len(ESTIMATED)]))),
                              "confused_with": near, "cos": cos[near]}
    return out


def study(with_fuel: bool = False, extra: dict[str, float] | None = None) -> list[dict]:
    """:func:`point_table` at every point of :data:`POINTS`."""
    return [{"name": n, "with_fuel": with_fuel, **point_table(H, V, m, dT, with_fuel, extra)} for n, H, V, m, dT in POINTS]


def pairs_never_told_apart(rows: list[dict], cos_limit: float = 0.99) -> list[tuple[str, str]]:
    """The channel pairs whose parity directions stay within ``cos_limit`` of each other at every
    point: no single operating point tells them apart."""
    out = []
    for a, b in itertools.combinations(rows[0]["channels"], 2):
        if all(r["channels"][a]["confused_with"] == b and r["channels"][a]["cos"] >= cos_limit for r in rows):
            out.append((a, b))
    return out
