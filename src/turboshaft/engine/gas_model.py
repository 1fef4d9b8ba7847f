"""Which gas properties the engine's components use: real gas, or the report's own relations.

Every component reads enthalpy from temperature and back through one of these objects, named
by the station it is at (the paper's stations, :mod:`.stations`):

* :class:`RealGas` (the default): NASA-polynomial air and kerosene products
  (:mod:`turboshaft.thermo.gas`), the fuel-air ratio included, with the two constants that
  absorb the difference to the report's cycle, both calibrated on Table B.1
  (``constants.STATION43_ENTHALPY_LOSS``, ``constants.COMBUSTOR_EFFICIENCY_SCALE``);
* :class:`ReportGas`: NASA TM-100991's linear station fits (Table A.1, Eqs. 10, 21-24, 27,
  29-30, 35-36): H2 = KH2 T2, H3 = KH31 T3 + KH32, H41 = KH411 T41 + KH412 and
  T41 = KT411 H41 + KT412, the re-entry ahead of the power turbine as H45 = KH45 H44,
  T45 = KT451 H45 + KT452, T49 = KT491 H49 + KT492; no fuel-air ratio dependence and no
  calibrated constant.

The report's enthalpies are on their own scales (each fit has its own zero); a component
only ever differences enthalpies of one scale, or adds the fuel's heating value to the
station-3 enthalpy exactly as the report's Eq. (21) does. SI inside: the fits are converted
here, once.
"""

from __future__ import annotations

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine import units as u
from turboshaft.engine.mixer import mix, mix_streams
from turboshaft.jit import GAS_RANGE, OK, envelope_error, kernel
from turboshaft.thermo import gas

_B = u.BTU_PER_LBM          # J/kg per Btu/lbm
_R = u.RANKINE              # K per degR

#: the gas models as the compiled kernels name them
REPORT, REAL = 0, 1
#: the stations a component reads properties at, as the compiled kernels name them
S2, S3, S41, S42, S44, S45 = range(6)
STATIONS = {"2": S2, "3": S3, "41": S41, "42": S42, "44": S44, "45": S45}


class RealGas:
    """Real-gas properties, fuel-air ratio included (the default)."""

    name = "real"
    code = REAL
    combustor_efficiency_scale = k.COMBUSTOR_EFFICIENCY_SCALE
    station43_loss = k.STATION43_ENTHALPY_LOSS

    def h(self, station: str, T: float, far: float = 0.0) -> float:
        """Enthalpy [J/kg] at ``station`` and temperature ``T`` [K]."""
        return _checked(*gas_h(REAL, STATIONS[station], float(T), float(far)), station, T, far)

    def T(self, station: str, h: float, far: float = 0.0, T_guess: float | None = None) -> float:
        """Temperature [K] at ``station`` whose enthalpy is ``h`` [J/kg]."""
        return gas.T_from_h(h, far, T_guess=T_guess or 1000.0)

    def stage4_bleed(self, T2: float, T3: float, h2: float, h3: float) -> float:
        """Enthalpy [J/kg] of the stage-4 (station 2.4) bleed. The report's compressor torque,
        Eq. (39), Qc ~ WA2 (KQC1 H3 - H2) + WA3 KQC2 H3 with KQC1 + KQC2 = 1, is WA3 (H3 - H2)
        + WA24 (KQC1 H3 - H2): the bleed leaves with the enthalpy KQC1 H3 on the report's
        scale H3 = KH31 T3 + KH32; its temperature on that scale is placed on the real-gas
        curve."""
        return _checked(*stage4_bleed(REAL, float(T2), float(T3), float(h2), float(h3)), "2.4", T3, 0.0)

    def mix43(self, W_gas: float, T_gas: float, h_gas: float, far_gas: float, W_air: float, T_air: float,
              T_guess: float | None = None) -> tuple[float, float, float]:
        """The cooling re-entry ahead of the power turbine (paper's station 43): adiabatic
        mixing less the calibrated loss (the role of the report's KH45). (W, T, far)."""
        return mix(W_gas, T_gas, far_gas, W_air, T_air, self.station43_loss, T_guess=T_guess)


class ReportGas:
    """NASA TM-100991's station fits of enthalpy (Table A.1); no calibrated constant."""

    name = "report"
    code = REPORT
    combustor_efficiency_scale = 1.0
    station43_loss = 0.0

    #: H = a T + b [Btu/lbm, degR] by station; the stations behind the gas-generator turbine use
    #: the report's inverse fits T = c H + d, inverted here (H = (T - d) / c). The report prints
    #: no fit for the gas-generator turbine's exit (its cycle needs only H44 there): T42 is read
    #: on the station-41 fit, and only reported, never fed back (the re-entry works on H).
    _H_OF_T = {"2": (0.239, 0.0), "3": (0.2496, -8.4), "41": (0.3010, -86.905)}
    _T_OF_H = {"41": (3.322, 288.7), "42": (3.322, 288.7), "44": (3.519, 179.1), "45": (3.516, 172.3)}

    def h(self, station: str, T: float, far: float = 0.0) -> float:
        return report_h(STATIONS[station], float(T))

    def T(self, station: str, h: float, far: float = 0.0, T_guess: float | None = None) -> float:
        return report_T(STATIONS[station], float(h))

    def stage4_bleed(self, T2: float, T3: float, h2: float, h3: float) -> float:
        """KQC1 H3, Eq. (39) as printed."""
        return stage4_bleed(REPORT, float(T2), float(T3), float(h2), float(h3))[0]

    def mix43(self, W_gas: float, T_gas: float, h_gas: float, far_gas: float, W_air: float, T_air: float,
              T_guess: float | None = None) -> tuple[float, float, float]:
        """Eq. (29): H45 = KH45 H44, the cooling flow adding mass (Eq. 44); T45 from Eq. (30)."""
        W, T, far, _ = mix43(REPORT, W_gas, T_gas, h_gas, far_gas, W_air, T_air, 0.0)
        return W, T, far


def _fits(table: dict) -> np.ndarray:
    """A station fit table as the kernels read it: one row (slope, offset) per station code,
    NaN where the station has no fit of that direction."""
    out = np.full((len(STATIONS), 2), np.nan)
    for name, fit in table.items():
        out[STATIONS[name]] = fit
    return out


_FIT_H_OF_T, _FIT_T_OF_H = _fits(ReportGas._H_OF_T), _fits(ReportGas._T_OF_H)


@kernel
def report_h(st, T):
    """The report's enthalpy [J/kg] at station code ``st`` and ``T`` [K] (Table A.1 fits)."""
    a, b = _FIT_H_OF_T[st, 0], _FIT_H_OF_T[st, 1]
    if a == a:        # the station has an H(T) fit
        return (a * T / _R + b) * _B
    c, d = _FIT_T_OF_H[st, 0], _FIT_T_OF_H[st, 1]
    return (T / _R - d) / c * _B


@kernel
def report_T(st, h):
    """The report's temperature [K] at station code ``st`` whose enthalpy is ``h`` [J/kg]."""
    c, d = _FIT_T_OF_H[st, 0], _FIT_T_OF_H[st, 1]
    if c == c:        # the station has a T(H) fit
        return (c * h / _B + d) * _R
    a, b = _FIT_H_OF_T[st, 0], _FIT_H_OF_T[st, 1]
    return (h / _B - b) / a * _R


@kernel
def gas_h(model, st, T, far):
    """(enthalpy [J/kg], status) of gas model ``model`` at station code ``st``, ``T`` [K], ``far`` [1]."""
    if model == REPORT:
        return report_h(st, T), OK
    if not gas.state_valid(T, far):
        return 0.0, GAS_RANGE
    return gas.enthalpy(T, far), OK


@kernel
def gas_T(model, st, h, far, T_guess):
    """(temperature [K], status) of gas model ``model`` at station code ``st`` with enthalpy
    ``h`` [J/kg]; ``T_guess`` [K] starts the real gas's inversion (0: 1000 K)."""
    if model == REPORT:
        return report_T(st, h), OK
    return gas.invert(True, h, far, T_guess if T_guess != 0.0 else 1000.0)


@kernel
def stage4_bleed(model, T2, T3, h2, h3):
    """(enthalpy [J/kg] of the stage-4 bleed, status): :meth:`RealGas.stage4_bleed`,
    :meth:`ReportGas.stage4_bleed`."""
    if model == REPORT:
        return k.K_QC1 * h3, OK
    H3_report = k.K_H31 * T3 + k.K_H32
    T24 = (k.K_QC1 * H3_report - k.K_H32) / k.K_H31
    return gas_h(REAL, S3, min(max(T24, T2), T3), 0.0)


@kernel
def mix43(model, W_gas, T_gas, h_gas, far_gas, W_air, T_air, T_guess):
    """(W, T, far, status) of the cooling re-entry ahead of the power turbine:
    :meth:`RealGas.mix43`, :meth:`ReportGas.mix43`."""
    if model == REPORT:
        air_gas = W_gas / (1.0 + far_gas)
        far = far_gas * air_gas / (air_gas + W_air) if W_air > 0.0 else far_gas
        return W_gas + max(W_air, 0.0), report_T(S44, k.K_H45 * h_gas), far, OK
    return mix_streams(W_gas, T_gas, far_gas, W_air, T_air, k.STATION43_ENTHALPY_LOSS, T_guess)


def _checked(value: float, status: int, station: str, T: float, far: float) -> float:
    if status != OK:
        gas.check_state(T, far)
        raise envelope_error(status, f"gas properties at station {station}")
    return value


REAL_GAS = RealGas()
REPORT_GAS = ReportGas()
GAS_MODELS = {"real": REAL_GAS, "report": REPORT_GAS}
