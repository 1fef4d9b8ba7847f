"""Required power of a single-main-rotor helicopter (momentum and blade-element estimates).

Total power the engines deliver, for gross weight W, true forward speed V, climb rate Vc and
main-rotor speed Omega (Leishman, *Principles of Helicopter Aerodynamics*, 2nd ed., 2006,
ch. 2 and 5; Johnson, *Helicopter Theory*, 1980, ch. 2):

    induced   P_i  = kappa T v_i,   v_i = v_h^2 / sqrt(V^2 + (Vc + v_i)^2),   v_h^2 = T / (2 rho A),
              kappa = kappa_h (1 + k_mu mu^2): the induced-power factor grows with advance ratio as
              the inflow loses uniformity (Leishman 2006, sec. 5.4.4)
    profile   P_0  = (sigma Cd0 / 8) rho A (Omega R)^3 (1 + K mu^2),          mu = V / (Omega R)
    parasite  P_p  = 1/2 rho V^3 f
    climb     P_c  = W Vc
    tail      the tail rotor balances the main-rotor torque, T_tr = Q_mr / l_tr, with its own
              induced (edgewise flow V) and profile power
    losses    P_engines = (P_main + P_tail) / eta_transmission

T = W (1 + download) carries the fuselage download under the rotor wake. The Glauert inflow
is solved by Newton's method; the vortex-ring region (descent slower than the rotor's own
induced velocity at low speed) is outside this model and refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from turboshaft.errors import ConvergenceError, EnvelopeError
from turboshaft.jit import OK, kernel
from turboshaft.thermo.atmosphere import density

G0 = 9.80665            # m/s^2
LBF = 4.4482216152605   # N per lbf


@dataclass(frozen=True)
class RotorcraftParameters:
    """Geometry and calibrated coefficients of a single-main-rotor helicopter.

    Geometry of the UH-60A (Howlett, *UH-60A Black Hawk Engineering Simulation Program*,
    NASA CR-166309, 1981, as commonly quoted): main rotor radius 8.18 m (26.83 ft), 4 blades
    of chord 0.527 m (1.73 ft), 27.0 rad/s; tail rotor radius 1.68 m (5.5 ft), 4 blades of chord
    0.247 m (0.81 ft), 124.6 rad/s (1190 rpm), 9.93 m (32.6 ft) behind the main-rotor shaft.

    The coefficients below ``calibrated`` were fitted together (least squares,
    ``turboshaft.helicopter.calibration``) to NASA TM-100991 Table B.1 (16,825 lb, sea level:
    hover, 80 kt level, 80 kt descending at 1000 ft/min) and to the paper's HPP_r of Tables 2
    and 3 taken as one engine's share at the paper's gross weight ``paper_gross_weight``
    (fitted too, since the paper does not state it).
    """

    radius: float = 8.18                   # m
    blades: int = 4
    chord: float = 0.527                   # m
    omega: float = 27.0                    # rad/s, nominal main-rotor speed (Np = 100 %)
    tail_radius: float = 1.68              # m
    tail_blades: int = 4
    tail_chord: float = 0.247              # m
    tail_omega: float = 124.6              # rad/s at nominal main-rotor speed
    tail_arm: float = 9.93                 # m
    advance_ratio_factor: float = 4.65     # K of the profile power, Leishman eq. 5.61 (Bennett)
    engines: int = 2
    # calibrated (see class docstring; fitted values of turboshaft.helicopter.calibration, 4 digits).
    # The fit ends with flat_plate_area, induced_growth, download and transmission_efficiency on
    # the edges of their plausible ranges: the two target sets pull a momentum model apart
    # (Table B.1's hover is low against its 80 kt point; the paper's 12 m/s point is high).
    induced_factor: float = 1.071          # kappa_h, hover induced-power factor [1]
    induced_growth: float = 10.0           # k_mu, growth of kappa with mu^2 [1]
    profile_drag: float = 0.008755         # Cd0 [1]
    flat_plate_area: float = 1.5           # f [m^2]
    download: float = 0.06                 # fraction of W [1]
    transmission_efficiency: float = 0.99  # [1]
    paper_gross_weight: float = 62330.0    # N (14,012 lb), the weight at which the paper's HPP_r is met
    calibrated: tuple = field(default=("induced_factor", "induced_growth", "profile_drag", "flat_plate_area",
                                       "download", "transmission_efficiency", "paper_gross_weight"), repr=False)

    @property
    def disk_area(self) -> float:
        return math.pi * self.radius**2

    @property
    def solidity(self) -> float:
        return self.blades * self.chord / (math.pi * self.radius)

    @property
    def tail_solidity(self) -> float:
        return self.tail_blades * self.tail_chord / (math.pi * self.tail_radius)

    def with_(self, **changes) -> "RotorcraftParameters":
        return replace(self, **changes)


UH60A = RotorcraftParameters()
#: The weight of NASA TM-100991 Table B.1: 16,825 lb.
TABLE_B1_WEIGHT = 16825.0 * LBF
#: The paper's gross mass [kg] (the fitted weight of its HPP_r, 14,012 lb): a scenario's default
PAPER_MASS = UH60A.paper_gross_weight / G0
#: The airframe's gross-mass range [kg]: the UH-60A's empty weight, 10,624 lb, and its maximum
#: gross weight with an external load, 22,000 lb (as commonly quoted from the US Army's UH-60A
#: fact sheet; the report and the paper give neither). A flight outside it is refused.
MASS_RANGE = (10624.0 * LBF / G0, 22000.0 * LBF / G0)


def gross_weight(mass: float, p: RotorcraftParameters = UH60A) -> float:
    """The weight [N] of gross ``mass`` [kg]; the paper's mass gives its fitted weight exactly
    (62,330 N, not 62,330.00000000001: runs at the default mass reproduce bit for bit)."""
    return p.paper_gross_weight if mass == p.paper_gross_weight / G0 else mass * G0


@dataclass(frozen=True)
class PowerBreakdown:
    """Required power and its parts, all in W (``total`` at the engines, all engines together)."""

    total: float
    per_engine: float
    induced: float
    profile: float
    parasite: float
    climb: float
    tail: float
    transmission_loss: float
    induced_velocity: float  # m/s
    main_rotor_torque: float  # N m


#: the rotor kernel's status codes beyond :data:`~turboshaft.jit.OK`: the vortex-ring state
#: (momentum theory does not hold) and a Glauert inflow that did not converge
VORTEX_RING = 1
NO_INFLOW = 2
NO_TAIL_INFLOW = 3     # the tail rotor's (edgewise, no climb)


def glauert_inflow(v_h: float, V: float, Vc: float) -> float:
    """Induced velocity [m/s] from v = v_h^2 / sqrt(V^2 + (Vc + v)^2), for hover induced
    velocity ``v_h``, edgewise speed ``V`` and climb rate ``Vc`` (all m/s)."""
    v, status = inflow_kernel(float(v_h), float(V), float(Vc))
    if status != OK:
        raise _inflow_error(status, v_h, V, Vc)
    return v


def _inflow_error(status: int, v_h: float, V: float, Vc: float) -> Exception:
    if status == VORTEX_RING:
        return EnvelopeError(
            f"descent at {-Vc:.1f} m/s with forward speed {V:.1f} m/s is in or near the vortex-ring state "
            f"(hover induced velocity {v_h:.1f} m/s); momentum theory does not hold there")
    return ConvergenceError(f"Glauert inflow did not converge (v_h={v_h}, V={V}, Vc={Vc})")


@kernel
def inflow_kernel(v_h, V, Vc):
    """:func:`glauert_inflow` compiled: (v [m/s], status: OK, VORTEX_RING or NO_INFLOW). Newton's
    method on f(v) = v sqrt(V^2 + (Vc + v)^2) - v_h^2 from v_h (hover) or v_h^2 / V (edgewise)."""
    if Vc < -0.5 * v_h and V < 1.5 * v_h:
        return 0.0, VORTEX_RING
    v = v_h if V < v_h else v_h * v_h / max(V, 1e-9)
    for _ in range(50):
        u = Vc + v
        s = math.sqrt(V * V + u * u)     # u * u, not u ** 2: pow's square and the product may differ in the last bit
        f = v * s - v_h * v_h
        df = s + v * u / s
        step = f / df
        v_new = v - step
        if v_new <= 0:
            v_new = 0.5 * v
        if abs(v_new - v) < 1e-12 * v_h:
            return v_new, OK
        v = v_new
    return v, NO_INFLOW


def _coefficients(p: RotorcraftParameters) -> tuple:
    """The parameters :func:`power_kernel` takes, in its order (floats)."""
    return tuple(float(v) for v in (
        p.disk_area, p.radius, p.download, p.induced_factor, p.induced_growth, p.solidity, p.profile_drag,
        p.advance_ratio_factor, p.flat_plate_area, p.tail_omega, p.omega, p.tail_arm, p.tail_radius,
        math.pi * p.tail_radius**2, p.tail_solidity, p.transmission_efficiency))


@kernel
def power_kernel(W, Om, rho, speed, climb_rate, c):
    """:func:`required_power`'s sums compiled, for gross weight ``W`` [N], rotor speed ``Om``
    [rad/s], density ``rho`` [kg/m^3], ``speed`` and ``climb_rate`` [m/s] and the coefficients
    ``c`` (:func:`_coefficients`): (status, v_h [m/s] of the rotor whose inflow failed, total,
    P_i, P_0, P_p, P_c, P_tail [W], v_i [m/s], Q_main [N m])."""
    (A, R, download, induced_factor, induced_growth, solidity, profile_drag, k_mu, f_area, tail_omega_0, omega_0,
     tail_arm, tail_radius, A_tr, tail_solidity, eta) = c
    tip = Om * R
    mu = speed / tip
    T = W * (1.0 + download)
    v_h = math.sqrt(T / (2.0 * rho * A))
    v_i, status = inflow_kernel(v_h, speed, climb_rate)
    if status != OK:
        return status, v_h, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    kappa = induced_factor * (1.0 + induced_growth * mu * mu)
    P_i = kappa * T * v_i
    P_0 = solidity * profile_drag / 8.0 * rho * A * tip**3.0 * (1.0 + k_mu * mu * mu)
    P_p = 0.5 * rho * speed**3.0 * f_area
    P_c = W * climb_rate
    P_main = P_i + P_0 + P_p + P_c
    Q_main = P_main / Om
    # tail rotor: thrust to balance the main-rotor torque; edgewise flow at the flight speed
    tail_omega = tail_omega_0 * Om / omega_0
    T_tr = max(Q_main, 0.0) / tail_arm
    v_h_tr = math.sqrt(T_tr / (2.0 * rho * A_tr)) if T_tr > 0 else 0.0
    v_tr = 0.0
    if T_tr > 0:
        v_tr, status = inflow_kernel(v_h_tr, speed, 0.0)
        if status != OK:
            return NO_TAIL_INFLOW, v_h_tr, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    mu_tr = speed / (tail_omega * tail_radius)
    P_tail = (kappa * T_tr * v_tr + tail_solidity * profile_drag / 8.0 * rho * A_tr
              * (tail_omega * tail_radius) ** 3.0 * (1.0 + k_mu * mu_tr * mu_tr))
    total = (P_main + P_tail) / eta
    return OK, v_h, total, P_i, P_0, P_p, P_c, P_tail, v_i, Q_main


def _checked(altitude: float, speed: float, climb_rate: float, weight: float | None, omega: float | None,
             p: RotorcraftParameters) -> tuple[float, float]:
    """(gross weight [N], rotor speed [rad/s]) of :func:`required_power`'s arguments, checked."""
    if not math.isfinite(altitude + speed + climb_rate):      # a finite sum: all three finite
        for name, v in (("altitude", altitude), ("speed", speed), ("climb rate", climb_rate)):
            if not math.isfinite(v):
                raise EnvelopeError(f"{name} must be a finite number, got {v!r}")
    if speed < 0:
        raise EnvelopeError(f"forward speed must be >= 0 m/s, got {speed}")
    W = p.paper_gross_weight if weight is None else weight
    if not (math.isfinite(W) and W > 0):
        raise EnvelopeError(f"gross weight must be a positive number of newtons, got {W!r}")
    Om = p.omega if omega is None else omega
    if not (math.isfinite(Om) and 0.5 * p.omega <= Om <= 1.3 * p.omega):
        raise EnvelopeError(f"rotor speed {Om!r} rad/s is outside 50-130 % of nominal {p.omega} rad/s")
    tip = Om * p.radius
    mu = speed / tip
    if mu > 0.45:
        raise EnvelopeError(f"advance ratio {mu:.3f} (speed {speed:g} m/s at a tip speed of {tip:.0f} m/s) is beyond "
                            f"0.45: outside this model (the UH-60A's rotor at its rated speed: at most {0.45 * tip:.1f} m/s)")
    return W, Om


def _sums(altitude: float, speed: float, climb_rate: float, weight: float | None, omega: float | None,
          p: RotorcraftParameters, delta_T: float) -> tuple:
    """:func:`power_kernel`'s result (status OK) for :func:`required_power`'s arguments, checked."""
    W, Om = _checked(altitude, speed, climb_rate, weight, omega, p)
    out = power_kernel(float(W), float(Om), density(altitude, delta_T), float(speed), float(climb_rate),
                       _coefficients_of(p))
    if out[0] != OK:
        raise _inflow_error(out[0], out[1], speed, 0.0 if out[0] == NO_TAIL_INFLOW else climb_rate)
    return out


_COEFFICIENTS: dict = {}


def _coefficients_of(p: RotorcraftParameters) -> tuple:
    """:func:`_coefficients`, kept per parameter set (a frame of the plant asks each time; by
    identity: a frozen dataclass of twenty fields hashes them all at every look-up)."""
    kept = _COEFFICIENTS.get(id(p))
    if kept is None or kept[0] is not p:
        if len(_COEFFICIENTS) > 32:
            _COEFFICIENTS.clear()
        kept = _COEFFICIENTS[id(p)] = (p, _coefficients(p))
    return kept[1]


def required_power(altitude: float, speed: float, climb_rate: float = 0.0, weight: float | None = None,
                   omega: float | None = None, p: RotorcraftParameters = UH60A, delta_T: float = 0.0) -> PowerBreakdown:
    """Power the engines must deliver for flight at ``altitude`` [m], true forward ``speed``
    [m/s], ``climb_rate`` [m/s, up positive], gross ``weight`` [N] (default: the paper's) and
    main-rotor speed ``omega`` [rad/s] (default nominal). Compiled: :func:`power_kernel`."""
    _, _, total, P_i, P_0, P_p, P_c, P_tail, v_i, Q_main = _sums(altitude, speed, climb_rate, weight, omega, p, delta_T)
    return PowerBreakdown(total, total / p.engines, P_i, P_0, P_p, P_c, P_tail, total - (P_i + P_0 + P_p + P_c) - P_tail,
                          v_i, Q_main)


def per_engine_power(altitude: float, speed: float, climb_rate: float = 0.0, weight: float | None = None,
                     omega: float | None = None, p: RotorcraftParameters = UH60A, delta_T: float = 0.0) -> float:
    """:func:`required_power`'s ``per_engine`` [W] alone (what the plant's drive train asks every
    frame: no breakdown built)."""
    total = _sums(altitude, speed, climb_rate, weight, omega, p, delta_T)[2]
    return total / p.engines
