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

from turboshaft.engine import constants as k
from turboshaft.engine import units as u
from turboshaft.engine.mixer import mix
from turboshaft.thermo import gas

_B = u.BTU_PER_LBM          # J/kg per Btu/lbm
_R = u.RANKINE              # K per degR


class RealGas:
    """Real-gas properties, fuel-air ratio included (the default)."""

    name = "real"
    combustor_efficiency_scale = k.COMBUSTOR_EFFICIENCY_SCALE
    station43_loss = k.STATION43_ENTHALPY_LOSS

    def h(self, station: str, T: float, far: float = 0.0) -> float:
        """Enthalpy [J/kg] at ``station`` and temperature ``T`` [K]."""
        return gas.h(T, far)

    def T(self, station: str, h: float, far: float = 0.0, T_guess: float | None = None) -> float:
        """Temperature [K] at ``station`` whose enthalpy is ``h`` [J/kg]."""
        return gas.T_from_h(h, far, T_guess=T_guess or 1000.0)

    def stage4_bleed(self, T2: float, T3: float, h2: float, h3: float) -> float:
        """Enthalpy [J/kg] of the stage-4 (station 2.4) bleed. The report's compressor torque,
        Eq. (39), Qc ~ WA2 (KQC1 H3 - H2) + WA3 KQC2 H3 with KQC1 + KQC2 = 1, is WA3 (H3 - H2)
        + WA24 (KQC1 H3 - H2): the bleed leaves with the enthalpy KQC1 H3 on the report's
        scale H3 = KH31 T3 + KH32; its temperature on that scale is placed on the real-gas
        curve."""
        H3_report = k.K_H31 * T3 + k.K_H32
        T24 = (k.K_QC1 * H3_report - k.K_H32) / k.K_H31
        return gas.h(min(max(T24, T2), T3))

    def mix43(self, W_gas: float, T_gas: float, h_gas: float, far_gas: float, W_air: float, T_air: float,
              T_guess: float | None = None) -> tuple[float, float, float]:
        """The cooling re-entry ahead of the power turbine (paper's station 43): adiabatic
        mixing less the calibrated loss (the role of the report's KH45). (W, T, far)."""
        return mix(W_gas, T_gas, far_gas, W_air, T_air, self.station43_loss, T_guess=T_guess)


class ReportGas:
    """NASA TM-100991's station fits of enthalpy (Table A.1); no calibrated constant."""

    name = "report"
    combustor_efficiency_scale = 1.0
    station43_loss = 0.0

    #: H = a T + b [Btu/lbm, degR] by station; the stations behind the gas-generator turbine use
    #: the report's inverse fits T = c H + d, inverted here (H = (T - d) / c). The report prints
    #: no fit for the gas-generator turbine's exit (its cycle needs only H44 there): T42 is read
    #: on the station-41 fit, and only reported, never fed back (the re-entry works on H).
    _H_OF_T = {"2": (0.239, 0.0), "3": (0.2496, -8.4), "41": (0.3010, -86.905)}
    _T_OF_H = {"41": (3.322, 288.7), "42": (3.322, 288.7), "44": (3.519, 179.1), "45": (3.516, 172.3)}

    def h(self, station: str, T: float, far: float = 0.0) -> float:
        if station in self._H_OF_T:
            a, b = self._H_OF_T[station]
            return (a * T / _R + b) * _B
        c, d = self._T_OF_H[station]
        return (T / _R - d) / c * _B

    def T(self, station: str, h: float, far: float = 0.0, T_guess: float | None = None) -> float:
        if station in self._T_OF_H:
            c, d = self._T_OF_H[station]
            return (c * h / _B + d) * _R
        a, b = self._H_OF_T[station]
        return (h / _B - b) / a * _R

    def stage4_bleed(self, T2: float, T3: float, h2: float, h3: float) -> float:
        """KQC1 H3, Eq. (39) as printed."""
        return k.K_QC1 * h3

    def mix43(self, W_gas: float, T_gas: float, h_gas: float, far_gas: float, W_air: float, T_air: float,
              T_guess: float | None = None) -> tuple[float, float, float]:
        """Eq. (29): H45 = KH45 H44, the cooling flow adding mass (Eq. 44); T45 from Eq. (30)."""
        air_gas = W_gas / (1.0 + far_gas)
        far = far_gas * air_gas / (air_gas + W_air) if W_air > 0.0 else far_gas
        return W_gas + max(W_air, 0.0), self.T("44", k.K_H45 * h_gas), far


REAL_GAS = RealGas()
REPORT_GAS = ReportGas()
GAS_MODELS = {"real": REAL_GAS, "report": REPORT_GAS}
