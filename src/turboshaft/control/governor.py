"""Engine controller: a power-turbine speed governor acting on fuel flow, with collective
(load) anticipation, gas-generator speed and T45 limiters, and the acceleration and
deceleration fuel limits of the T700 hydromechanical unit.

A simplified form of the T700 control of NASA TM-100991 Appendix C, keeping its limits:

* speed loop: PI on the Np error (reference 100 %), added to a load-anticipation fuel flow
  from the rotor's demanded power (the role of the collective pitch input, XLDSH, in the HMU);
* limiters, lowest wins: a proportional Ng limiter at NGREF = 101 % and a T45 limiter at
  T45REF = 2004 degR (1113 K) (Table C.1, pdf p.83-84);
* HMU limits on Wf/Ps3 (lbm/hr per psia): acceleration WFPAC = F_HM7(T2, Ng) (Figure C30,
  pdf p.101), deceleration WFPDC = AWFP Ng + BWFP limited to [WFPDCL, WFPDCH] = [1.45, 2.10]
  (AWFP = 0.05909, BWFP = -3.927, Table C.1), and absolute WFMIN..WFMAX = 65..785 lbm/hr.

The PI integrator is clamped (no wind-up) while a limit holds the fuel flow.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources

import numpy as np

from turboshaft.engine import units as u

# Table C.1 (pdf p.83-84)
AWFP = 0.05909          # lbm in^2/(lbf hr %)
BWFP = -3.927           # lbm in^2/(lbf hr)
WFPDCL, WFPDCH = 1.45, 2.10
WFMIN = 65.0 * u.LB_PER_HR      # kg/s
WFMAX = 785.0 * u.LB_PER_HR     # kg/s
NGREF = 101.0                   # % Ng
T45REF = 2004.0 * u.RANKINE     # K, the report's station 4.5 (the paper's 44)
#: Wf/Ps3 in lbm/hr per psia -> kg/s per Pa
RATIO_UNIT = u.LB_PER_HR / u.PSI


class _Bilinear:
    """Bilinear interpolation on a regular grid, pure Python for scalar speed; clamps to the
    grid's edges (a schedule holds its end values)."""

    def __init__(self, x: np.ndarray, y: np.ndarray, z: np.ndarray):
        self.x0, self.dx, self.nx = float(x[0]), float(x[1] - x[0]), len(x)
        self.y0, self.dy, self.ny = float(y[0]), float(y[1] - y[0]), len(y)
        self.z = z.tolist()

    def __call__(self, xq: float, yq: float) -> float:
        fx = min(max((xq - self.x0) / self.dx, 0.0), self.nx - 1.000001)
        fy = min(max((yq - self.y0) / self.dy, 0.0), self.ny - 1.000001)
        i, j = int(fx), int(fy)
        tx, ty = fx - i, fy - j
        z = self.z
        return ((1 - tx) * ((1 - ty) * z[i][j] + ty * z[i][j + 1])
                + tx * ((1 - ty) * z[i + 1][j] + ty * z[i + 1][j + 1]))


@lru_cache(maxsize=1)
def _accel_schedule() -> _Bilinear:
    """F_HM7 on a regular (T2 degR, Ng %) grid: each T2 curve resampled on common Ng points,
    the T2 curves resampled on a regular T2 grid (linear between curves)."""
    text = resources.files("turboshaft.data.t700").joinpath("schedules", "fhm7_accel_limit.csv").read_text()
    rows = [r for r in csv.DictReader(io.StringIO("\n".join(ln for ln in text.splitlines() if ln and not ln.startswith("#"))))]
    curves: dict[float, list[tuple[float, float]]] = {}
    for r in rows:
        curves.setdefault(float(r["t2_degR"]), []).append((float(r["pcnghl_pct"]), float(r["wfpac"])))
    t2s = sorted(curves)
    ng = np.linspace(56.0, 103.0, 95)
    table = np.array([np.interp(ng, *zip(*sorted(curves[t]))) for t in t2s])
    t2_grid = np.linspace(t2s[0], t2s[-1], 40)
    regular = np.array([[np.interp(t, t2s, table[:, j]) for j in range(len(ng))] for t in t2_grid])
    return _Bilinear(t2_grid, ng, regular)


@dataclass
class GovernorGains:
    """Gains of the speed loop and the limiters (tuned here: the report's ECU is a more detailed
    lead-lag network, Appendix C)."""

    kp: float = 2.0e-3        # kg/s of fuel per % Np error
    ki: float = 1.5e-3        # kg/s per (% Np s)
    k_ng: float = 5.0e-3      # kg/s per % Ng over the limit
    k_t45: float = 5.0e-4     # kg/s per K over the limit


@dataclass
class Governor:
    """Fuel-flow command for one engine, one control frame at a time.

    ``anticipation``: (a, b) of the load-anticipation fuel flow a + b P [kg/s, kg/J] for a
    demanded power P [W] (from two trims of the engine, see :meth:`from_trims`).
    """

    anticipation: tuple[float, float]
    gains: GovernorGains = field(default_factory=GovernorGains)
    np_ref: float = 100.0
    integral: float = 0.0
    last_limit: str = "none"

    def __post_init__(self):
        self._accel = _accel_schedule()

    @classmethod
    def from_trims(cls, p1: float, wf1: float, p2: float, wf2: float, **kw) -> "Governor":
        b = (wf2 - wf1) / (p2 - p1)
        return cls(anticipation=(wf1 - b * p1, b), **kw)

    def limits(self, ng_pct: float, T2: float, ps3: float) -> tuple[float, float]:
        """(min, max) fuel flow [kg/s] of the HMU at gas-generator speed ``ng_pct`` [%], inlet
        ``T2`` [K] and compressor static pressure ``ps3`` [Pa]."""
        wfpac = self._accel(T2 / u.RANKINE, ng_pct)
        wfpdc = min(max(AWFP * ng_pct + BWFP, WFPDCL), WFPDCH)
        return max(WFMIN, wfpdc * RATIO_UNIT * ps3), min(WFMAX, wfpac * RATIO_UNIT * ps3)

    def command(self, dt: float, np_pct: float, ng_pct: float, T44: float, T2: float, ps3: float,
                demand_power: float) -> float:
        """Fuel flow [kg/s] for the next frame from the measured speeds [%], T45 (paper's T44) [K],
        T2 [K], Ps3 [Pa] and the demanded power [W]."""
        if not math.isfinite(np_pct + ng_pct + T44 + ps3 + demand_power):    # a finite sum: all finite
            for name, v in (("Np", np_pct), ("Ng", ng_pct), ("T45", T44), ("Ps3", ps3), ("power demand", demand_power)):
                if not math.isfinite(v):
                    raise ValueError(f"governor input {name} is not finite: {v!r}")
        g = self.gains
        e = self.np_ref - np_pct
        a, b = self.anticipation
        wf_speed = a + b * demand_power + g.kp * e + self.integral + g.ki * e * dt
        wf = wf_speed
        limit = "none"
        if ng_pct > NGREF:
            wf_ng = wf_speed - g.k_ng * (ng_pct - NGREF) * 10.0
            if wf_ng < wf:
                wf, limit = wf_ng, "Ng"
        if T44 > T45REF:
            wf_t = wf_speed - g.k_t45 * (T44 - T45REF) * 10.0
            if wf_t < wf:
                wf, limit = wf_t, "T45"
        lo, hi = self.limits(ng_pct, T2, ps3)
        if wf > hi:
            wf, limit = hi, "acceleration"
        elif wf < lo:
            wf, limit = lo, "deceleration"
        if limit == "none" or (limit in ("acceleration", "Ng", "T45") and e < 0) or (limit == "deceleration" and e > 0):
            self.integral += g.ki * e * dt          # integrate only when it does not wind up
        self.last_limit = limit
        return wf
