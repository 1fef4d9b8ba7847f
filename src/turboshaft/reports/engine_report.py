"""``turboshaft engine-report``: the engine over its whole operating line and in the report's
fuel steps, as figures and a Markdown report (``reports/engine/``).

1. **Operating line** at sea-level static, Np 100 %, no ram (the report's test condition): a
   fresh engine (cold start) trimmed at each of :data:`OPERATING_LINE_WF` fuel flows from below
   ground idle to maximum power, and trimmed at speed at as many gas-generator speeds over
   the same range; every solve is counted, and the curves Ng(Wf), shp(Wf), Ps3(Ng) drawn.
2. **Fuel steps** of the report's Figs 9 and 10 (Np held), with and without the station-4.1
   heat sink, in the report's units: T41 and T45 against their new steady values, Ng at the
   times the report's text discusses, and when the torque crosses zero on the deceleration.
3. Table B.1 at its three trims, each entry's error.

Why one file of some 320 lines: one report (Table B.1, the steady curves, the operating
line, the fuel steps), its figures beside the numbers they draw.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from turboshaft.engine import units as u
from turboshaft.engine.dynamics import run_fuel_schedule
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.report_tables import (
    B1_COLUMNS,
    FUEL_STEP_TIME,
    FUEL_STEPS,
    NP_TABLE_B1,
    REPORT_LABELS,
    TABLE_B1,
    fuel_step,
    report_condition,
    report_row,
)
from turboshaft.errors import TurboshaftError
from turboshaft.reports import save_figure

#: fuel flows of the operating line [lb/hr]: from the least fuel that holds a steady state with
#: the power turbine held at 100 % (119 lb/hr at 61 % Ng here: below it the power turbine,
#: motored, needs more fuel at lower speed, and no steady state exists), through ground idle
#: (Fig. 6's 136 lb/hr at 70 %), to the maps' top (100 % NGc near 850 lb/hr)
OPERATING_LINE_WF = tuple(float(w) for w in np.linspace(120.0, 900.0, 30))
#: gas-generator speeds [%] of the trim-at-speed sweep, over the same line
OPERATING_LINE_NG = tuple(float(n) for n in np.linspace(63.0, 101.0, 30))

def operating_line(wf_lb_hr=OPERATING_LINE_WF, ng_pct=OPERATING_LINE_NG) -> dict:
    """Cold-start trims along the line: by fuel flow and by gas-generator speed."""
    cond = report_condition()
    by_fuel, by_speed = [], []
    for wf in wf_lb_hr:
        t0 = time.perf_counter()
        try:
            s = TurboshaftEngine().trim(cond, wf=wf * u.LB_PER_HR, np_pct=100.0)
            by_fuel.append({"Wf_lb_hr": wf, "ok": True, "Ng_pct": s.Ng, "NGc_pct": s.NGc, "shp": s.power / u.HP,
                            "Ps3_psia": s.ps3 / u.PSI, "T41_R": s.T41 / u.RANKINE, "T45_R": s.T44 / u.RANKINE,
                            "SMC": s.SMC, "iterations": s.iterations, "ms": 1e3 * (time.perf_counter() - t0),
                            "warnings": s.warnings})
        except TurboshaftError as exc:
            by_fuel.append({"Wf_lb_hr": wf, "ok": False, "error": str(exc)})
    for ng in ng_pct:
        try:
            s = TurboshaftEngine().trim_at_speed(cond, ng, 100.0)
            by_speed.append({"Ng_pct": ng, "ok": True, "Wf_lb_hr": s.Wf / u.LB_PER_HR, "shp": s.power / u.HP})
        except TurboshaftError as exc:
            by_speed.append({"Ng_pct": ng, "ok": False, "error": str(exc)})
    good = [r for r in by_fuel if r["ok"]]
    mono = {k: bool(np.all(np.diff([r[k] for r in good]) > 0)) for k in ("Ng_pct", "shp", "Ps3_psia")}
    warned = {}
    for r in good:
        for w in r["warnings"]:
            key = w.split(" (")[0]
            warned[key] = warned.get(key, 0) + 1
    return {"by_fuel": by_fuel, "by_speed": by_speed, "converged_fuel": len(good),
            "converged_speed": sum(r["ok"] for r in by_speed), "monotone": mono, "warnings": warned}


def fuel_steps(dt: float = 0.05) -> dict:
    """The report's Figs 9 and 10 with and without the heat sink, rows in the report's units,
    and the figures of merit."""
    cond = report_condition()
    out = {}
    for name in FUEL_STEPS:
        sched = fuel_step(name)
        end = TurboshaftEngine().trim(cond, wf=sched(sched.duration), np_pct=100.0)
        for hs in (True, False):
            states = run_fuel_schedule(TurboshaftEngine(), cond, sched, dt=dt, hold_np=True, heat_sink=hs)
            rows = [report_row(i * dt, s) for i, s in enumerate(states)]
            out[(name, hs)] = {"rows": rows, "merit": _merit(rows, end, name)}
    return out


def _merit(rows: list[dict], end, name: str) -> dict:
    t = np.array([r["t_s"] for r in rows])
    after = t >= FUEL_STEP_TIME

    def col(c):
        return np.array([r[c] for r in rows])

    up = FUEL_STEPS[name][1] > FUEL_STEPS[name][0]
    T41, T45, ng, q = col("T41_R"), col("T45_R"), col("PCNG_pct"), col("TORQ45_ftlbf")
    T41_end, T45_end = end.T41 / u.RANKINE, end.T44 / u.RANKINE
    pick = (lambda a: float(a[after].max())) if up else (lambda a: float(a[after].min()))
    zero = np.nonzero(after & (q <= 0.0))[0]
    return {"T41_extreme_R": pick(T41), "T41_new_steady_R": T41_end,
            "T41_beyond_steady_R": (pick(T41) - T41_end) * (1 if up else -1),
            "T45_extreme_R": pick(T45), "T45_new_steady_R": T45_end,
            "T45_beyond_steady_R": (pick(T45) - T45_end) * (1 if up else -1),
            "Ng_at_s": {f"{s:g}": float(np.interp(s, t, ng)) for s in (0.5, 1.0, 1.5, 2.0, 3.0, 4.5)},
            "Ng_new_steady_pct": end.Ng, "Ng_end_pct": float(ng[-1]),
            "torque_zero_s": float(t[zero[0]]) if len(zero) else None}


def table_b1(gas: str = "report") -> list[dict]:
    """Each Table B.1 entry beside the engine's (gas model ``gas``), error in per cent."""
    cond = report_condition()
    out = []
    for name, (shp, values) in TABLE_B1.items():
        s = TurboshaftEngine(gas=gas).trim(cond, power=shp * u.HP, np_pct=NP_TABLE_B1)
        for (col, unit, f), ref in zip(B1_COLUMNS, values):
            out.append({"trim": name, "quantity": col, "unit": unit, "report": ref, "turboshaft": f(s),
                        "error_pct": 100.0 * (f(s) - ref) / ref})
    return out


#: calibrated constants each gas model needs (engine.constants, engine.gas_model)
CALIBRATED = {"report": (), "real": ("STATION43_ENTHALPY_LOSS", "COMBUSTOR_EFFICIENCY_SCALE")}


def gas_comparison() -> dict:
    """The two gas models against the report: Table B.1, the twelve linear models, and their
    calibrated constants."""
    from turboshaft.engine.linear import judge

    out = {}
    for gas in ("report", "real"):
        errs = np.array([r["error_pct"] for r in table_b1(gas)])
        lin = {}
        for dof in (2, 3, 5, 6):
            rs = [judge(t, dof, gas=gas) for t in TABLE_B1]
            lin[dof] = {k: sum(r[k] for r in rs) for k in ("elements_within", "elements_judged", "eigenvalues_within",
                                                         "eigenvalues_judged")}
        out[gas] = {"b1_max_pct": float(np.max(np.abs(errs))), "b1_rms_pct": float(np.sqrt(np.mean(errs**2))),
                    "linear": lin, "calibrated": CALIBRATED[gas]}
    return out


def plot_report_units(runs: list[list[dict]], path, title: str = "", labels=None, styles=None) -> None:
    """PCNG, PS3, T41, T45, TORQ45 and WF against time in the report's units (its Figs 9-10),
    one line per run (rows as :func:`~turboshaft.engine.report_tables.report_row` gives)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(len(REPORT_LABELS), 1, figsize=(7, 11), sharex=True)
    for k, rows in enumerate(runs):
        t = [r["t_s"] for r in rows]
        for a, col in zip(ax, REPORT_LABELS):
            a.plot(t, [r[col] for r in rows], (styles or ["-"] * len(runs))[k],
                   label=(labels[k] if labels else None))
    for a, lab in zip(ax, REPORT_LABELS.values()):
        a.set_ylabel(lab, fontsize=8)
        a.grid(alpha=0.3)
    if labels:
        ax[0].legend(fontsize=8)
    ax[-1].set_xlabel("time [s]")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)


def report_curves() -> dict:
    """The report's Figs 6-8 (its real-time model's steady curves) and the engine's error at
    each printed point: {fig: {"points": [(x, y, error %)], "rms_pct", "upper_rms_pct"}}."""
    from turboshaft.engine.report_tables import STEADY_CURVES, UPPER_RANGE, steady_curve_errors

    out = {}
    for fig in STEADY_CURVES:
        pts = np.array(steady_curve_errors(fig))
        up = pts[pts[:, 0] >= UPPER_RANGE[fig]]
        out[fig] = {"points": pts.tolist(), "rms_pct": float(np.sqrt(np.mean(pts[:, 2] ** 2))),
                    "upper_rms_pct": float(np.sqrt(np.mean(up[:, 2] ** 2))), "max_pct": float(np.abs(pts[:, 2]).max())}
    return out


def plot_operating_line(line: dict, path, curves: dict | None = None) -> None:
    """The engine's steady line (cold starts) in the manner of the report's Figs 6-8, with the
    report's own points (``curves``: :func:`report_curves`) beside it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    good = [r for r in line["by_fuel"] if r["ok"]]
    wf = [r["Wf_lb_hr"] for r in good]
    fig, ax = plt.subplots(1, 3, figsize=(13, 4))
    ax[0].plot(wf, [r["Ng_pct"] for r in good], "o-", ms=3, label="turboshaft")
    ax[0].set(xlabel="WF [lb/hr]", ylabel="PCNG [%]", title="Fig. 6")
    ax[1].plot(wf, [r["shp"] for r in good], "o-", ms=3, label="turboshaft")
    ax[1].axhline(0.0, color="k", lw=0.6)
    ax[1].set(xlabel="WF [lb/hr]", ylabel="shaft power [shp]", title="Fig. 7")
    ax[2].plot([r["Ng_pct"] for r in good], [r["Ps3_psia"] for r in good], "o-", ms=3, label="turboshaft")
    ax[2].set(xlabel="PCNG [%]", ylabel="PS3 [psia]", title="Fig. 8")
    for a, fig_name in zip(ax, ("fig6", "fig7", "fig8")):
        if curves and fig_name in curves:
            c = curves[fig_name]
            p = np.array(c["points"])
            a.plot(p[:, 0], p[:, 1], "k^", ms=4, mfc="none",
                   label=f"TM-100991 real-time model (rms {c['rms_pct']:.2f} %)")
        a.legend(fontsize=7, loc="upper left" if fig_name == "fig6" else "lower right")
    for a in ax:
        a.grid(alpha=0.3)
    ax[2].axvspan(min(r["Ng_pct"] for r in good), 65.0, color="0.9")
    ax[2].text(0.02, 0.95, "below the lowest printed\nf1 speed line (65 %)", transform=ax[2].transAxes, fontsize=7,
               va="top")
    fig.suptitle("Steady operating line, sea level static, Np 100 %: a cold start at every point", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)


def markdown(line: dict, steps: dict, b1: list[dict], gases: dict | None = None, curves: dict | None = None) -> str:
    n_f, n_s = len(line["by_fuel"]), len(line["by_speed"])
    good = [r for r in line["by_fuel"] if r["ok"]]
    lines = ["# The engine over its operating line and in the report's fuel steps", "",
             "Written by `turboshaft engine-report`. Sea level static, no ram, Np 100 % (NASA TM-100991's test "
             "condition).", "",
             "## Table B.1", "", "| trim | quantity | report | turboshaft | error |", "|---|---|---|---|---|"]
    for r in b1:
        lines.append(f"| {r['trim']} | {r['quantity']} [{r['unit']}] | {r['report']:.5g} | {r['turboshaft']:.5g} | "
                     f"{r['error_pct']:+.2f} % |")
    worst = max(b1, key=lambda r: abs(r["error_pct"]))
    lines += ["", f"Largest error: {worst['quantity']} at {worst['trim']}, {worst['error_pct']:+.2f} %.", ""]
    if gases:
        lines += ["## Gas properties: the report's relations or real gas", "",
                  "Both models against the report: Table B.1 and the twelve linear models of Appendix B (elements at "
                  "least 5 % of their row's largest within 15 %, eigenvalues within 10 %, summed over the three trims; "
                  "the 6-DOF printed spectra are not judged). The default is the first row.", "",
                  "| gas model | calibrated constants | Table B.1 max / rms | 2-DOF | 3-DOF | 5-DOF | 6-DOF | "
                  "eigenvalues 2 / 3 / 5-DOF |", "|---|---|---|---|---|---|---|---|"]
        for gas, g in gases.items():
            el = " | ".join(f"{g['linear'][d]['elements_within']}/{g['linear'][d]['elements_judged']}" for d in (2, 3, 5, 6))
            ev = " / ".join(f"{g['linear'][d]['eigenvalues_within']}/{g['linear'][d]['eigenvalues_judged']}"
                            for d in (2, 3, 5))
            cal = ", ".join(f"`{c}`" for c in g["calibrated"]) or "none"
            lines.append(f"| {gas} | {cal} | {g['b1_max_pct']:.2f} / {g['b1_rms_pct']:.2f} % | {el} | {ev} |")
        lines.append("")
    if curves:
        from turboshaft.engine.maps import DEFAULT_KIND
        from turboshaft.engine.report_tables import UPPER_RANGE

        lines += ["## The report's steady curves (Figs 6-8)", "",
                  "The report's real-time model, digitized from its Figures 6-8 (sea level static, Np 100 %, ground "
                  "idle to maximum), against a cold-start trim of this engine at every printed point: by fuel flow "
                  f"for Figs 6 and 7, at speed for Fig. 8. The maps are read as {DEFAULT_KIND} lookups "
                  "(`engine.maps.DEFAULT_KIND`); no constant was calibrated on these curves.", "",
                  "| figure | points | rms, whole range | rms, upper range | worst point |", "|---|---|---|---|---|"]
        label = {"fig6": "6, Ng(Wf)", "fig7": "7, shp(Wf)", "fig8": "8, Ps3(Ng)"}
        unit = {"fig6": "lb/hr", "fig7": "lb/hr", "fig8": "% Ng"}
        for f, c in curves.items():
            worst = max(c["points"], key=lambda q: abs(q[2]))
            lines.append(f"| {label[f]} | {len(c['points'])} | {c['rms_pct']:.2f} % | {c['upper_rms_pct']:.2f} % "
                         f"(from {UPPER_RANGE[f]:g} {unit[f]}) | {worst[2]:+.2f} % at {worst[0]:.0f} {unit[f]} |")
        lines.append("")
    lines += ["## Operating line", "", "![operating line](operating_line.png)", "",
              f"Cold starts converged: **{line['converged_fuel']}/{n_f}** by fuel flow "
              f"({OPERATING_LINE_WF[0]:.0f}-{OPERATING_LINE_WF[-1]:.0f} lb/hr), **{line['converged_speed']}/{n_s}** "
              f"by gas-generator speed ({OPERATING_LINE_NG[0]:.0f}-{OPERATING_LINE_NG[-1]:.0f} %). Monotone in Wf: "
              + ", ".join(f"{k} {'yes' if v else 'NO'}" for k, v in line["monotone"].items()) + ".", "",
              "Points outside a printed map (the solve goes on, the state carries the warning): "
              + ("; ".join(f"{k}: {v} of {len(good)}" for k, v in line["warnings"].items()) or "none") + ".", "",
              f"Median time of a cold trim: {np.median([r['ms'] for r in good]):.1f} ms.", "",
              "| Wf [lb/hr] | Ng [%] | shp | Ps3 [psia] | T41 [°R] | T45 [°R] | SMC | Newton its |",
              "|---|---|---|---|---|---|---|---|"]
    for r in line["by_fuel"]:
        if r["ok"]:
            lines.append(f"| {r['Wf_lb_hr']:.1f} | {r['Ng_pct']:.2f} | {r['shp']:.1f} | {r['Ps3_psia']:.2f} | "
                         f"{r['T41_R']:.0f} | {r['T45_R']:.0f} | {r['SMC']:.3f} | {r['iterations']} |")
        else:
            lines.append(f"| {r['Wf_lb_hr']:.1f} | failed: {r['error']} | | | | | | |")
    lines += ["", "## The report's fuel steps (Figs 9 and 10), Np held", "",
              f"Steps at t = {FUEL_STEP_TIME:g} s (the instant is not printed in the report); solid: with the "
              "station-4.1 heat sink, dashed: without.", ""]
    for name in FUEL_STEPS:
        lines += [f"![{name}]({name}.png)", ""]
    lines += ["| step | heat sink | T41 extreme / new steady [°R] | beyond | T45 extreme / new steady [°R] | beyond "
              "| Ng at 1 / 2 / 3 / 4.5 s [%] | Ng new steady | torque zero at |", "|---|---|---|---|---|---|---|---|---|"]
    for (name, hs), v in steps.items():
        m = v["merit"]
        ng = " / ".join(f"{m['Ng_at_s'][k]:.1f}" for k in ("1", "2", "3", "4.5"))
        tz = f"{m['torque_zero_s']:.2f} s" if m["torque_zero_s"] is not None else "--"
        lines.append(f"| {name} {FUEL_STEPS[name][0]:.0f} -> {FUEL_STEPS[name][1]:.0f} lb/hr | {'on' if hs else 'off'} "
                     f"| {m['T41_extreme_R']:.0f} / {m['T41_new_steady_R']:.0f} | {m['T41_beyond_steady_R']:+.0f} "
                     f"| {m['T45_extreme_R']:.0f} / {m['T45_new_steady_R']:.0f} | {m['T45_beyond_steady_R']:+.0f} "
                     f"| {ng} | {m['Ng_new_steady_pct']:.1f} | {tz} |")
    lines += ["", "'beyond': how far the temperature goes past its new steady value (positive: an overshoot on the "
              "acceleration, an undershoot on the deceleration)."]
    return "\n".join(lines) + "\n"


def run(out_dir="reports/engine", log=print) -> Path:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    log("Table B.1 ...")
    b1 = table_b1()
    log("the two gas models against Table B.1 and the twelve linear models ...")
    gases = gas_comparison()
    log(f"operating line: {len(OPERATING_LINE_WF)} cold trims by fuel flow, {len(OPERATING_LINE_NG)} by speed ...")
    line = operating_line()
    log("the report's steady curves (Figs 6-8) ...")
    curves = report_curves()
    plot_operating_line(line, out / "operating_line.png", curves)
    log("fuel steps of Figs 9 and 10, with and without the heat sink ...")
    steps = fuel_steps()
    for name in FUEL_STEPS:
        a, b = FUEL_STEPS[name]
        plot_report_units([steps[(name, True)]["rows"], steps[(name, False)]["rows"]], out / f"{name}.png",
                          title=f"TM-100991 {name.replace('fig', 'Fig. ')} input: {a:.0f} -> {b:.0f} lb/hr, Np held",
                          labels=["heat sink", "no heat sink"], styles=["-", "--"])
    path = out / "engine.md"
    path.write_text(markdown(line, steps, b1, gases, curves))
    log(f"wrote {path}")
    return path

