"""The T700 component maps of NASA TM-100991 Appendix A (Figures A1-A11, pdf pp. 56-66),
loaded once from ``turboshaft/data/t700/maps`` and converted to SI where they are loaded.

Corrected quantities use the report's references T_std = 518.67 degR (288.15 K) and
P_std = 14.696 psia (101325 Pa): theta2 = T2 / T_std, delta2 = P2 / P_std (Eqs. 5, 8).
Corrected gas-generator speed NGc stays in percent of rated (44700 rpm), as the maps print it.

Outside each table's digitized range the value continues linearly with the end slope (the
fractions f3-f6 and f10 hold their end value instead); every evaluation that leaves a range is
reported by the component through ``Stations.warnings``.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from functools import cached_property, lru_cache
from importlib import resources

import numpy as np

from turboshaft.engine import units as u
from turboshaft.engine.map_kernels import compressor_flow, pt_flow_value, speed_line
from turboshaft.engine.tables import MultiTable1D, Table1D
from turboshaft.errors import EnvelopeError
from turboshaft.jit import OK


def _read_csv(name: str) -> list[dict[str, str]]:
    text = resources.files("turboshaft.data.t700").joinpath("maps", name).read_text(encoding="utf-8")
    lines = [ln for ln in text.replace("\r", "").splitlines() if ln.strip() and not ln.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))


def _xy(name: str, xscale: float = 1.0, yscale: float = 1.0) -> tuple[list[float], list[float]]:
    rows = _read_csv(name)
    return [float(r["x"]) * xscale for r in rows], [float(r["y"]) * yscale for r in rows]


class CompressorMap:
    """f1 (Figure A1): corrected flow WA2c [kg/s] against static pressure ratio Ps3/P2 and
    corrected speed NGc [%], 11 speed lines of 7 printed points each.

    Each speed line's 7 points are indexed k = 0..6: k = 0-1 the flat left extension (the flow
    does not depend on pressure ratio there), k = 1 the knee, k = 6 the right end of the
    printed line. Between speed lines every point k moves with speed (``across``, a
    :class:`~turboshaft.engine.tables.Table1D` kind: "bridged", smoothly across the 11 lines but
    straight across the 65-80 % gap; "pchip"; or "linear", straight between neighbouring lines as
    the report's table lookup; separately for its pressure ratio and its flow), so the speed line
    at any NGc is built from 7 interpolated points and read by PCHIP in pressure ratio. Beyond k = 6
    the line continues linearly with its end slope; below 65 % or above 100 % NGc the points
    extrapolate linearly.

    The **surge line** is the locus of the k = 6 ends: the report does not model surge (pdf
    p.20), and the printed lines stop there. ``surge_pressure_ratio(WA2c)`` gives its pressure
    ratio as a function of corrected flow.

    **Below the lowest printed line** (65 %; ground idle is about 65-69 %, the report's
    sub-idle fuel steps go lower) the map is continued by similarity: every point k of a
    speed line follows the power laws WA2c ~ NGc^a_k and (Ps3/P2 - 1) ~ NGc^b_k that join
    the two lowest printed lines (65 and 80 %; a_k = 1.7-2.0, b_k = 3.3-3.7 here), the usual
    fan-law form of part-speed map extension. The lines so built at :data:`SUB_IDLE_SPEEDS`
    join the printed ones before the speed interpolation, so the map stays C1 across 65 %;
    they are derived at load time from the printed lines, and a point on them is reported
    as outside the map like any other extrapolation.
    """

    #: corrected speeds [%] of the similarity lines built below the lowest printed one
    SUB_IDLE_SPEEDS = (30.0, 40.0, 50.0, 57.5)

    def __init__(self, across: str = "bridged"):
        rows = _read_csv("f1_compressor_mass_flow.csv")
        lines: dict[float, list[tuple[int, float, float]]] = {}
        for r in rows:
            lines.setdefault(float(r["ngc_pct"]), []).append(
                (int(r["k"]), float(r["ps3_p2"]), float(r["wa2c_lbm_per_s"]) * u.LBM))
        printed = sorted(lines)
        pts = {s: sorted(lines[s]) for s in printed}
        if any(len(p) != 7 for p in pts.values()):
            raise ValueError("f1: every speed line must have 7 points")
        self.lines = dict(pts)                      # the printed lines only
        self.ngc_range = (printed[0], printed[-1])
        pts.update(self._similarity_lines(pts[printed[0]], pts[printed[1]], printed[0], printed[1]))
        self.speeds = sorted(pts)
        # columns 0-6: Ps3/P2 of points k = 0..6; columns 7-13: their WA2c [kg/s]
        self._points = MultiTable1D(
            self.speeds,
            [[pts[s][k][1] for s in self.speeds] for k in range(7)]
            + [[pts[s][k][2] for s in self.speeds] for k in range(7)],
            "f1 speed-line points", kind=across)
        self._surge = Table1D([pts[s][6][2] for s in self.speeds], [pts[s][6][1] for s in self.speeds],
                              "surge line PR(WA2c)", "kg/s", "1")

    @classmethod
    def _similarity_lines(cls, low, next_, n_low, n_next):
        """Speed lines at SUB_IDLE_SPEEDS from the two lowest printed ones (see the class doc).
        Point k = 0 keeps its pressure ratio (the flat left end, below 1)."""
        ln_ratio = math.log(n_next / n_low)
        out = {}
        for n in cls.SUB_IDLE_SPEEDS:
            if n >= n_low:
                continue
            r = math.log(n / n_low)
            line = []
            for (k, pr0, w0), (_, pr1, w1) in zip(low, next_):
                a = math.log(w1 / w0) / ln_ratio
                pr = pr0 if k == 0 else 1.0 + (pr0 - 1.0) * math.exp(r * math.log((pr1 - 1.0) / (pr0 - 1.0)) / ln_ratio)
                line.append((k, pr, w0 * math.exp(a * r)))
            if any(b[1] <= a_[1] for a_, b in zip(line, line[1:])):
                raise ValueError(f"f1: the similarity line at {n} % would not increase in pressure ratio")
            out[n] = line
        return out

    def _line(self, ngc: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        pr, w, d = np.empty(7), np.empty(7), np.empty(7)
        speed_line(self._points.packed, float(ngc), pr, w, d)
        return pr, w, d

    def knee(self, ngc: float) -> tuple[float, float]:
        """(Ps3/P2 [1], WA2c [kg/s]) of the speed line's knee (point k = 1) at ``ngc`` [%]: where
        the steady operating line runs, a cold start's compressor guess."""
        x, w, _ = self._line(ngc)
        return float(x[1]), float(w[1])

    def flow(self, pr: float, ngc: float) -> tuple[float, float]:
        """Corrected flow [kg/s] and its slope d WA2c / d(Ps3/P2) at (pr, ngc [%])."""
        w, slope, _ = compressor_flow(self._points.packed, float(ngc), float(pr))
        return w, slope

    def surge_pressure_ratio(self, wa2c: float) -> float:
        """Ps3/P2 of the surge line at corrected flow ``wa2c`` [kg/s]."""
        return self._surge(wa2c)

    def in_map(self, pr: float, ngc: float) -> bool:
        x, _, _ = self._line(ngc)
        return self.ngc_range[0] <= ngc <= self.ngc_range[1] and pr <= x[-1]




class PowerTurbineFlow:
    """f9 (Figure A9): power-turbine corrected flow W45c [kg/(s Pa)] against Ps9/P45 [1].

    Inside the printed range (Ps9/P45 0.30-0.85) the PCHIP table of the printed points. Above
    it the engine is at low power: with P45 close to the ambient static pressure the flow
    must vanish at Ps9/P45 = 1, which a linear continuation does not do (it would pass 70 %
    of the end flow with no pressure drop). There the table continues as the nozzle-like law

        W45c = C sqrt(1 - x^m),   x = Ps9/P45,

    with C and m fixed by the printed end's value and slope (C1 at 0.85; m = 7.2 here). At
    x >= 1 the power turbine would pass reverse flow: an :class:`~turboshaft.errors.EnvelopeError`
    (a solver shortens its step). Below the printed range the flow holds its end value
    (choked). Both continuations are reported by ``in_range`` as outside the map.
    """

    def __init__(self, table: Table1D):
        self.table = table
        self.name = table.name
        x1 = table.domain[1]
        y1, d1 = table(x1), table.derivative(x1 - 1e-12)     # the last printed segment's end slope
        if not (y1 > 0 and d1 < 0):
            raise ValueError("f9: the printed flow must be positive and falling at its right end")
        # y'/y = -m x^(m-1) / (2 (1 - x^m)) at x1, a falling function of m above m = 2: bisect
        want = -d1 / y1

        def g(m):
            return m * x1 ** (m - 1) / (2.0 * (1.0 - x1 ** m))

        lo, hi = 2.0, 200.0
        if not g(hi) < want < g(lo):
            raise ValueError(f"f9: no nozzle-law continuation matches the printed end (slope/value {want:.3f})")
        for _ in range(100):
            m = 0.5 * (lo + hi)
            if g(m) > want:
                lo = m
            else:
                hi = m
        self.m = m
        self.C = y1 / math.sqrt(1.0 - x1 ** m)
        self._x1 = x1
        #: [C, m, end of the printed range] for the compiled kernels
        self.params = np.array([self.C, self.m, x1])

    def __call__(self, x: float) -> float:
        value, status = pt_flow_value(self.table.packed, self.params, float(x))
        if status != OK:
            raise EnvelopeError(f"power turbine at Ps9/P45 = {x:.4f}: no forward flow at or above 1")
        return value

    def derivative(self, x: float) -> float:
        if x <= self._x1:
            return self.table.derivative(x)
        return -self.C * self.m * x ** (self.m - 1) / (2.0 * math.sqrt(1.0 - x ** self.m))

    def in_range(self, x: float) -> bool:
        return self.table.in_range(x)

    @property
    def x(self):
        return self.table.x



@dataclass(frozen=True)
class T700Maps:
    """All component maps of the report, in SI (see each table's ``name`` and units)."""

    compressor: CompressorMap
    temperature_ratio: Table1D      # f2: T3/T2 [1] vs Ps3/P2 [1]
    seal_bleed: Table1D             # f3: B1 [1] vs NGc [%]
    balance_bleed: Table1D          # f4: B2 [1] vs WA2c [kg/s]
    cooling_bleed: Table1D          # f5: B3 [1] vs WA2c [kg/s]
    combustor_efficiency: Table1D   # f6: eta [1] vs FAR [1]
    gg_turbine_energy: Table1D      # f7: dH_GT / theta41 [J/kg] vs P45/P41 [1]
    pt_energy: Table1D              # f8: dH_PT / theta45 [J/kg] vs P49/P45 [1]
    pt_flow: PowerTurbineFlow       # f9: W45c [kg/(s Pa)] vs Ps9/P45 [1]; W45 = W45c P45 / sqrt(theta45)
    exhaust_loss: Table1D           # f10: P49/Ps9 [1] vs NGc [%]
    heat_sink: Table1D              # f_hs: T41sgn [1] vs NGc [%]

    @cached_property
    def packed(self) -> np.ndarray:
        """Every map in one array, as the compiled kernels read it (one argument, cheap to pass
        from Python): 13 offsets, then each map's packed array, in the order of the ``M_*``
        constants of :mod:`.map_kernels` (its ``map_at`` finds one)."""
        c = self.compressor
        extra = np.array([*self.pt_flow.params, *c.ngc_range])
        parts = (c._points.packed, c._surge.packed, self.temperature_ratio.packed, self.seal_bleed.packed,
                 self.balance_bleed.packed, self.cooling_bleed.packed, self.combustor_efficiency.packed,
                 self.gg_turbine_energy.packed, self.pt_energy.packed, self.pt_flow.table.packed,
                 self.exhaust_loss.packed, self.heat_sink.packed, extra)
        offsets = np.cumsum([len(parts)] + [len(a) for a in parts[:-1]])
        return np.concatenate([offsets.astype(float), *parts])




#: how the maps are read between their printed points, by default: "bridged" (see
#: :mod:`turboshaft.engine.tables`): PCHIP where the printed points are dense, straight across
#: the two sparse gaps where PCHIP bows away from the printed straight segment — f7's 0.23-0.35
#: span of P45/P41 (the low-power gas-generator turbine: most of Figs 6-7's miss) and f1's
#: 65-80 % gap between speed lines (Fig. 8's) —, C1 everywhere. Measured against the report's
#: own steady curves (Figs 6-8, sea level static, Np 100 %, ground idle to maximum): rms 0.34 /
#: 0.93 / 0.54 % over the whole range, where "pchip" gives 1.60 / 1.47 / 1.30 %; the flown range
#: (the training grid, Table B.1's trims) is pchip's to the last bit. "linear" (every map straight
#: between its points, the report's own lookups, kinks included) meets the curves closer still
#: (0.29 / 0.60 / 0.41 %), but its kinks, inside the flown range, raise the learned estimators'
#: noise-free held-out error three- to tenfold (D_com 2.8 -> 9.5 permille, D_gas 1.5 -> 16.9 of
#: full scale, measured): it serves the report-method linear models. No constant was calibrated
#: on these curves.
DEFAULT_KIND = "bridged"


@lru_cache(maxsize=4)
def load_t700_maps(kind: str = DEFAULT_KIND) -> T700Maps:
    """Read and convert every map once (cached). ``kind`` is the interpolation of the 1-D maps
    f2-f10 and f_hs and of the compressor's f1 across its speed lines: "bridged" (default,
    :data:`DEFAULT_KIND`), "pchip" (C1 everywhere) or "linear" (the report's own table lookups,
    a kink at every printed point); along each f1 speed line the reading is PCHIP either way."""
    def t(*a, **kw):
        return Table1D(*a, kind=kind, **kw)

    return T700Maps(
        compressor=CompressorMap(kind),
        temperature_ratio=t(*_xy("f2_compressor_temperature.csv"), "f2 T3/T2", "1", "1"),
        seal_bleed=t(*_xy("f3_seal_bleed_fraction.csv"), "f3 B1", "%", "1", extrapolate="hold"),
        balance_bleed=t(*_xy("f4_pt_balance_bleed_fraction.csv", xscale=u.LBM), "f4 B2", "kg/s", "1",
                        extrapolate="hold"),
        cooling_bleed=t(*_xy("f5_tip_leak_cooling_bleed_fraction.csv", xscale=u.LBM), "f5 B3", "kg/s", "1",
                        extrapolate="hold"),
        combustor_efficiency=t(*_xy("f6_combustor_efficiency.csv"), "f6 eta", "1", "1", extrapolate="hold"),
        gg_turbine_energy=t(*_xy("f7_gg_turbine_energy.csv", yscale=u.BTU_PER_LBM), "f7 dH_GT/theta41",
                            "1", "J/kg"),
        pt_energy=t(*_xy("f8_pt_energy.csv", yscale=u.BTU_PER_LBM), "f8 dH_PT/theta45", "1", "J/kg"),
        pt_flow=PowerTurbineFlow(t(*_xy("f9_pt_mass_flow.csv", yscale=u.LBM / u.PSI), "f9 W45c", "1",
                                   "kg/(s Pa)", extrapolate="hold")),
        exhaust_loss=t(*_xy("f10_exhaust_pressure_loss.csv"), "f10 P49/Ps9", "%", "1", extrapolate="hold"),
        heat_sink=t(*_xy("fhs_heat_sink_constant.csv"), "f_hs T41sgn", "%", "1", extrapolate="hold"),
    )
