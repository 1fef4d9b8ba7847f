"""The report's published trims, defined once (NASA TM-100991 Table B.1, pdf p. 67), in the
report's units as printed: sea-level standard day, Np = 20895 rpm, per engine.

``TABLE_B1[name] = (shp, (Ng rpm, Wf lbm/hr, Ps3 psia, T41 degR, P45 psia, T45 degR))``; the
report takes P2 and T2 equal to ambient (Eqs. 1-2: no ram recovery)."""

from turboshaft.engine import constants as k
from turboshaft.engine import units as u

TABLE_B1 = {
    "hover": (911.1, (41638.0, 476.3, 176.34, 2292.0, 37.42, 1632.0)),
    "level 80 kt": (552.6, (39768.0, 349.3, 142.13, 2102.0, 30.66, 1501.0)),
    "descent 80 kt": (302.6, (38072.0, 267.7, 114.27, 1982.0, 25.54, 1424.0)),
}
#: how each Table B.1 column is read off an EngineState: (name, unit, getter in the report's
#: unit); the report's station 4.5 (power-turbine inlet) is the paper's 44
B1_COLUMNS = (
    ("Ng", "rpm", lambda s: s.Ng / 100.0 * k.NG_RATED / u.RPM),
    ("Wf", "lbm/hr", lambda s: s.Wf / u.LB_PER_HR),
    ("Ps3", "psia", lambda s: s.ps3 / u.PSI),
    ("T41", "degR", lambda s: s.T41 / u.RANKINE),
    ("P45", "psia", lambda s: s.p44 / u.PSI),
    ("T45", "degR", lambda s: s.T44 / u.RANKINE),
)
#: the trims' power-turbine speed, % of the 20900 rpm rated
NP_TABLE_B1 = 100.0 * 20895.0 / 20900.0

#: The report's open-loop fuel steps, lbm/hr (Figs 9 and 10, pdf pp. 45-46: "Response to a step
#: increase in fuel flow from 400 to 775 lbm per hour", "... decrease ... from 400 to 125"),
#: sea-level static, Np held by suppressing its integration (p. 25), over the figures' 0-5 s axis.
FUEL_STEPS = {"fig9": (400.0, 775.0), "fig10": (400.0, 125.0)}
FUEL_STEP_DURATION = 5.0   # s, the figures' time axis
#: The instant of the step is not printed; the figures' first reference markers, at the
#: pre-step level, sit near 0.1 s. Taken as 0.2 s, the fuel ramping over 1 ms.
FUEL_STEP_TIME = 0.2       # s


def report_condition():
    """The flight condition of the Table B.1 trims (sea level, static, no ram recovery)."""
    from turboshaft.engine.condition import FlightCondition

    return FlightCondition(0.0, 0.0, ram_recovery=0.0)


def fuel_step(name: str):
    """The fuel schedule of the report's Fig. 9 or 10 (``name`` "fig9" or "fig10"), in SI."""
    from turboshaft.engine import units as u
    from turboshaft.engine.dynamics import FuelSchedule

    if name not in FUEL_STEPS:
        raise ValueError(f"unknown fuel step {name!r}; one of {', '.join(FUEL_STEPS)}")
    a, b = (w * u.LB_PER_HR for w in FUEL_STEPS[name])
    t = FUEL_STEP_TIME
    return FuelSchedule([0.0, t, t + 1e-3, FUEL_STEP_DURATION], [a, a, b, b])


def trim_b1(name: str, engine=None):
    """(engine, state) of the Table B.1 trim ``name`` at the report's shaft power."""
    from turboshaft.engine import units as u
    from turboshaft.engine.engine import TurboshaftEngine

    if name not in TABLE_B1:
        raise ValueError(f"unknown Table B.1 trim {name!r}; one of {', '.join(TABLE_B1)}")
    e = engine or TurboshaftEngine()
    return e, e.trim(report_condition(), power=TABLE_B1[name][0] * u.HP, np_pct=NP_TABLE_B1)


#: an open-loop run's columns in the report's units (Figs 9-10: PCNG %, PS3 psia, T41 and T45
#: degR, TORQ45 ft lbf, WF lb/hr): name -> (EngineState attribute, SI per report unit); the
#: report's station 4.5 (power-turbine inlet) is the paper's 44
REPORT_COLUMNS = {"PCNG_pct": ("Ng", 1.0), "PS3_psia": ("ps3", u.PSI), "T41_R": ("T41", u.RANKINE),
                  "T45_R": ("T44", u.RANKINE), "TORQ45_ftlbf": ("torque", u.FT_LBF), "WF_lb_per_hr": ("Wf", u.LB_PER_HR)}
REPORT_LABELS = {"PCNG_pct": "PCNG [%]", "PS3_psia": "PS3 [psia]", "T41_R": "T41 [°R]", "T45_R": "T45 [°R]",
                 "TORQ45_ftlbf": "TORQ45 [ft lbf]", "WF_lb_per_hr": "WF [lb/hr]"}


def report_row(t: float, st) -> dict:
    """One state of a run at time ``t`` [s] in the report's units, with the SI values beside."""
    r = {"t_s": t}
    r.update({name: getattr(st, attr) / scale for name, (attr, scale) in REPORT_COLUMNS.items()})
    r.update(Np_pct=st.Np, ps3_Pa=st.ps3, T41_K=st.T41, T44_K=st.T44, torque_N_m=st.torque, Wf_kg_per_s=st.Wf,
             power_W=st.power, SMC=st.SMC)
    return r


#: the report's Figures 6-8 (its real-time model's steady curves, sea level static, Np 100 %):
#: name -> (file, x column, y column, what is trimmed, x in SI per printed unit, y per printed unit)
STEADY_CURVES = {
    "fig6": ("fig06_realtime.csv", "wf_pph", "ng_pct", "fuel", u.LB_PER_HR, 1.0),
    "fig7": ("fig07_realtime.csv", "wf_pph", "shp", "fuel", u.LB_PER_HR, u.HP),
    "fig8": ("fig08_realtime.csv", "ng_pct", "ps3_psia", "speed", 1.0, u.PSI),
}
#: where each figure's upper range starts (printed units: lb/hr of fuel, % Ng), as in issue #24
UPPER_RANGE = {"fig6": 250.0, "fig7": 250.0, "fig8": 80.0}


def steady_curve(name: str) -> tuple[list[float], list[float]]:
    """The digitized points of Figure 6, 7 or 8 (``name`` fig6/fig7/fig8) in SI: fuel flow [kg/s]
    -> Ng [%] or shaft power [W]; Ng [%] -> Ps3 [Pa]."""
    from importlib import resources

    file, xc, yc, _, xs, ys = STEADY_CURVES[name]
    text = resources.files("turboshaft.data.t700").joinpath("figures", file).read_text()
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    head = [c.strip() for c in lines[0].split(",")]
    i, j = head.index(xc), head.index(yc)
    rows = [[float(v) for v in ln.split(",")] for ln in lines[1:]]
    return [r[i] * xs for r in rows], [r[j] * ys for r in rows]


def steady_curve_errors(name: str, engine_factory=None) -> list[tuple[float, float, float]]:
    """(x in printed units, the report's y, per cent error of the engine's) at every point of
    Figure 6, 7 or 8: a fresh engine (cold start) trimmed by fuel flow (Figs 6, 7) or at speed
    (Fig. 8) at sea level static, no ram recovery, Np 100 %."""
    from turboshaft.engine.engine import TurboshaftEngine

    make = engine_factory or TurboshaftEngine
    _, _, _, by, xs, ys = STEADY_CURVES[name]
    cond = report_condition()
    out = []
    for x, y in zip(*steady_curve(name)):
        if by == "fuel":
            s = make().trim(cond, wf=x, np_pct=100.0)
            got = s.Ng if name == "fig6" else s.power
        else:
            got = make().trim_at_speed(cond, x, 100.0).ps3
        out.append((x / xs, y / ys, 100.0 * (got / y - 1.0)))
    return out
