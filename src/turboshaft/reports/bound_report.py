"""``turboshaft report --only bound``: reports/bound.md — the E1 any estimator could reach with
the signal contract's sensors, beside what mrr reaches, on the paper's nine points and
the flight suite, as the inlet-temperature sensor's noise is varied.

The floor of each judged window is :func:`turboshaft.studies.information.window_bound` (the day
read from T2, the health from every frame since its last change; the expected E1 of an
unbiased estimator at that bound, :func:`~turboshaft.studies.information.e1_floor`); a point's
floor is its window's, a flight's that of its worst window. Measured beside it: mrr (and
for the nine points `mrr-level`, trained on the level line at ISA, which does not read the day: it
is built in) flown with the same sensor noise, E1 mean over seeds. T2's noise "known" means a
sensor of 1e-6 K: the day given.

Why the report: issue 20 asks E1 <= 2 % on every flight and <= 1.5 / 1.0 % (worst / mean) on
the nine points for an estimator that holds in any flight, i.e. one that reads the day. The
bound says what that asks of the sensors.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from turboshaft.reports import save_figure
from turboshaft.signals import GAS_CHANNELS, RESIDUAL_CHANNELS

#: T2's sensor noise [K] asked about; 0 is the day given (a sensor of 1e-6 K)
T2_LEVELS = (1.0, 0.5, 0.25, 0.1, 0.0)
#: the T2 levels mrr is flown with (the contract's, and the day given)
FLOWN_LEVELS = (1.0, 0.0)
SEEDS = 10
FLIGHT_SEEDS = 5
#: the issue's bars [%]: the suite's worst window; the nine points' worst and mean
SUITE_BAR, NINE_WORST_BAR, NINE_MEAN_BAR = 2.0, 1.5, 1.0


def _noise(level: float) -> dict:
    return {"T2": level if level > 0 else 1e-6}


def _label(level: float) -> str:
    return f"{level:g} K" if level > 0 else "known"


def _nine_floors(point: str) -> list[float]:
    """The floor [%] of one of the paper's points at every T2_LEVELS with the contract's gas path
    (T3 among it), then with the paper's gas path alone at T2 1 K (its case: 40 s, the health's
    step at 5 s, the steady window at the end)."""
    from turboshaft.control.scenario import get
    from turboshaft.engine.health import Health
    from turboshaft.plant import coupled_trim
    from turboshaft.signals import FRAME_DT
    from turboshaft.studies import information as inf
    from turboshaft.studies.cases import EVENT_TIME

    sc = get(point)
    h = sc.health_events[0][1]
    st, _ = coupled_trim(sc.altitude, sc.speed, Health(**h))
    jac = inf.gas_path_jacobian(sc.altitude, sc.speed, 0.0, st.Ng, st.Np, h)
    jac4 = inf.gas_path_jacobian(sc.altitude, sc.speed, 0.0, st.Ng, st.Np, h, channels=GAS_CHANNELS)
    truth = [h.get(k, 0.0) for k in ("D_com", "D_gas", "D_pow")]
    n_h, n_d = round((sc.duration - EVENT_TIME) / FRAME_DT), round(sc.duration / FRAME_DT)
    out = [inf.e1_floor(inf.window_bound(sc.altitude, sc.speed, h, n_h, n_d, jacobian=jac, noise=_noise(v))[0],
                        truth, 1) for v in T2_LEVELS]
    sd4, _ = inf.window_bound(sc.altitude, sc.speed, h, n_h, n_d, jacobian=jac4, channels=GAS_CHANNELS)
    return out + [inf.e1_floor(sd4, truth, 1)]


def _flight_floors(name: str) -> tuple[list[float], float]:
    """A suite flight's floor [%] (its worst window's) at every T2_LEVELS and without T3, on its
    seed-0 run; and at T2 1 K the floor of the worst window like with like
    (:func:`~turboshaft.studies.information.worst_window_floor`), at each window's end and with
    the estimator at the bound at every frame (``every_frame``)."""
    from turboshaft.control.scenario import get
    from turboshaft.studies import information as inf
    from turboshaft.studies.cases import simulate

    run = simulate(get(name), 0)
    out, worst, every = [], math.nan, math.nan
    for v, channels in [*((v, RESIDUAL_CHANNELS) for v in T2_LEVELS), (1.0, GAS_CHANNELS)]:
        rows = inf.flight_floors(run, noise=_noise(v), channels=channels)
        out.append(max((w["E1_floor_pct"] for w in rows if not math.isnan(w["E1_floor_pct"])), default=math.nan))
        if v == 1.0 and channels == RESIDUAL_CHANNELS:
            worst, every = inf.worst_window_floor(rows), inf.worst_window_floor(rows, every_frame=True)
    return out, worst, every


def _flown(args) -> float:
    """(kind "point" | "flight", name, method, seed, T2 level) -> E1 [%] (a flight's worst window)."""
    from turboshaft.control.scenario import get
    from turboshaft.studies import flights
    from turboshaft.studies.cases import evaluate, simulate
    from turboshaft.training.baselines import built

    kind, name, method, seed, level = args
    sc = get(name)
    run = simulate(sc, seed, noise=_noise(level))
    if kind == "point":
        return evaluate(run, method, built(method))["E1_max_pct"]
    return flights.fly(sc, method, built(method), seed, run=run)["E1_max_pct"]


def _figure(points, nine, flown_nine, names, suite, flown_suite, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = np.arange(len(T2_LEVELS))
    labels = [_label(v) for v in T2_LEVELS]
    fig, ax = plt.subplots(1, 2, figsize=(13, 4.8), gridspec_kw={"width_ratios": [1, 1.6]})
    F = np.array([nine[p][: len(T2_LEVELS)] for p in points])
    F4 = np.array([nine[p][-1] for p in points])
    ax[0].plot(x, F.mean(axis=0), "o-", color="C0", label="floor, mean of the 9 points")
    ax[0].plot(x, F.max(axis=0), "s--", color="C0", label="floor, worst point")
    ax[0].plot([0], [F4.mean()], "o", color="0.5", label="floor without T3: mean")
    ax[0].plot([0], [F4.max()], "s", color="0.5", mfc="none", label="floor without T3: worst")
    for level, mk in zip(FLOWN_LEVELS, ("o", "s")):
        i = T2_LEVELS.index(level)
        e = np.array([flown_nine[("mrr", level)][p] for p in points])
        ax[0].plot([i], [e.mean()], "o", color="C3", ms=9, label="mrr flown: mean" if level == 1.0 else None)
        ax[0].plot([i], [e.max()], "s", color="C3", ms=9, mfc="none", label="mrr flown: worst" if level == 1.0 else None)
    ax[0].axhline(NINE_MEAN_BAR, color="k", lw=0.8, ls=":", label=f"issue's bars {NINE_MEAN_BAR:g} / {NINE_WORST_BAR:g} %")
    ax[0].axhline(NINE_WORST_BAR, color="k", lw=0.8, ls=":")
    ax[0].set_xticks(x, labels)
    ax[0].set_xlabel("T2 sensor noise (standard deviation)")
    ax[0].set_ylabel("E1 %")
    ax[0].set_title("The paper's nine points (40 s cases)", fontsize=10)
    ax[0].legend(fontsize=7)
    w = 0.2
    xs = np.arange(len(names))
    i1, i0 = T2_LEVELS.index(1.0), T2_LEVELS.index(0.0)
    ax[1].plot(xs - 1.5 * w, [suite[n][-1] for n in names], "_", color="0.3", ms=14, mew=2,
               label="floor without T3, T2 1 K")
    ax[1].bar(xs - 1.5 * w, [suite[n][i1] for n in names], w, color="C0", label="floor, T2 1 K")
    ax[1].bar(xs - 0.5 * w, [flown_suite[1.0][n] for n in names], w, color="C3", label="mrr flown, T2 1 K")
    ax[1].bar(xs + 0.5 * w, [suite[n][i0] for n in names], w, color="C0", alpha=0.45, label="floor, the day known")
    ax[1].bar(xs + 1.5 * w, [flown_suite[0.0][n] for n in names], w, color="C3", alpha=0.45,
              label="mrr flown, the day known")
    ax[1].axhline(SUITE_BAR, color="k", lw=0.8, ls=":", label=f"issue's bar {SUITE_BAR:g} %")
    ax[1].set_xticks(xs, names, rotation=35, ha="right", fontsize=8)
    ax[1].set_ylabel("E1 % of the worst window")
    ax[1].set_title(f"The flight suite (floor on seed 0; flown: mean of {FLIGHT_SEEDS} seeds)", fontsize=10)
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path, dpi=80)


def run(out_dir: Path = Path("reports"), seeds: int = SEEDS, flight_seeds: int = FLIGHT_SEEDS, log=print,
        workers: int | None = None) -> Path:
    """Compute the floors, fly mrr (and mrr-level on the nine points), write ``out_dir/bound.md``
    and its figure; returns the report's path."""
    from turboshaft.evaluation import paper
    from turboshaft.parallel.progress import map_with_progress
    from turboshaft.studies import flights
    from turboshaft.training.baselines import build

    t0 = time.perf_counter()
    out_dir.mkdir(parents=True, exist_ok=True)
    points, names = list(paper.POINTS), [s.name for s in flights.suite()]
    nine = dict(zip(points, map_with_progress(_nine_floors, points, "floors, nine points", log, workers, every=10.0,
                                              unit="points")))
    floors = dict(zip(names, map_with_progress(_flight_floors, names, "floors, flight suite", log, workers, every=10.0,
                                              unit="flights")))
    suite = {n: f[0] for n, f in floors.items()}
    worst = {n: f[1] for n, f in floors.items()}
    every = {n: f[2] for n, f in floors.items()}
    for m in ("mrr-level", "mrr"):
        build(m, log=log)
    jobs = ([("point", p, "mrr", s, v) for v in FLOWN_LEVELS for p in points for s in range(seeds)]
            + [("point", p, "mrr-level", s, 1.0) for p in points for s in range(seeds)]
            + [("flight", n, "mrr", s, v) for v in FLOWN_LEVELS for n in names for s in range(flight_seeds)])
    e1 = dict(zip(jobs, map_with_progress(_flown, jobs, "flown", log, workers, every=10.0, unit="runs")))

    def mean_over_seeds(kind, name, method, level, n):
        return float(np.mean([e1[(kind, name, method, s, level)] for s in range(n)]))

    flown_nine = {(m, v): {p: mean_over_seeds("point", p, m, v, seeds) for p in points}
                  for m, v in [("mrr", 1.0), ("mrr", 0.0), ("mrr-level", 1.0)]}
    flown_suite = {v: {n: mean_over_seeds("flight", n, "mrr", v, flight_seeds) for n in names}
                   for v in FLOWN_LEVELS}
    fig = out_dir / "bound.png"
    _figure(points, nine, flown_nine, names, suite, flown_suite, fig)
    F = np.array([nine[p] for p in points])
    lv = " | ".join(f"floor, T2 {_label(v)}" for v in T2_LEVELS) + " | floor without T3, T2 1 K"
    lines = [
        "# What E1 the sensors allow: the window bound with the day read from T2", "",
        f"Generated by `turboshaft report --only bound` ({time.strftime('%Y-%m-%d')}, {time.perf_counter() - t0:.0f} s). "
        "The floor is the E1 (the paper's, relative to the true value) an unbiased estimator at the Cramér-Rao bound "
        "would show on average: the onboard engine model linearized at the window's operating point, the measured "
        "p3, p44, T44, T45, T3 and T2 with the sensor model's noise (a column without T3: the paper's gas path), Ng, Np, H, Vx measured too, the health an unknown "
        "constant since its last change, the day (ISA deviation) an unknown constant over the whole flight and read "
        "like everything else (`turboshaft.studies.information.window_bound`; checked against the same problem solved "
        "frame by frame, and against the per-frame bound where the day is known). The paper's gas path says next to "
        "nothing of the day (its own per-frame information on it is that of a sensor of 9 to 2,700 K of noise when the "
        "health is unknown), and at fixed spool speeds one kelvin of it is 0.008-0.012 of D_com; T3, T2 times the "
        "compressor's temperature ratio, reads it: the day's bound over 40 s falls from 0.035 to 0.015 K.",
        "", f"![bound]({fig.name})", "",
        f"## The paper's nine points (40 s, the step at 5 s; flown: mean E1 over {seeds} seeds)", "",
        f"| point | {lv} | mrr flown, T2 1 K | mrr flown, the day known | mrr-level flown (the day built in) |",
        "|---|" + "---|" * (len(T2_LEVELS) + 4)]
    for p in points:
        lines.append(f"| {p} | " + " | ".join(f"{v:.2f}" for v in nine[p]) + " | "
                     + " | ".join(f"{flown_nine[k][p]:.2f}" for k in [("mrr", 1.0), ("mrr", 0.0), ("mrr-level", 1.0)])
                     + " |")
    for label, f in (("mean", np.mean), ("worst", np.max)):
        lines.append(f"| **{label}** | " + " | ".join(f"**{v:.2f}**" for v in f(F, axis=0)) + " | "
                     + " | ".join(f"**{f(list(flown_nine[k].values())):.2f}**"
                                  for k in [("mrr", 1.0), ("mrr", 0.0), ("mrr-level", 1.0)]) + " |")
    lines += ["", f"The issue's bars on the nine points, worst {NINE_WORST_BAR:g} % and mean {NINE_MEAN_BAR:g} %: "
              f"with the paper's gas path and T2 alone the floor is above them (worst {F[:, -1].max():.2f} %, mean "
              f"{F[:, -1].mean():.2f} %) — no unbiased estimator that reads the day meets them with those sensors; "
              f"with T3 (the contract's channels) the floor is worst {F[:, 0].max():.2f} %, mean {F[:, 0].mean():.2f} %. "
              "`mrr-level` does not read the day: its training put every case on a standard day, which is also why a hot or "
              "cold day reads as deterioration to it (issue 20: 410-550 % at ISA +-15 K).", "",
              f"## The flight suite (worst window; floor on seed 0's operating points, flown: mean over "
              f"{flight_seeds} seeds)", "",
              f"| flight | {lv} | floor of the worst window, T2 1 K | mrr flown, T2 1 K | flown / floor of the worst "
              "window | floor of the worst window, every frame at the bound | flown / it | mrr flown, the day known |",
              "|---|" + "---|" * (len(T2_LEVELS) + 7)]
    for n in names:
        lines.append(f"| {n} | " + " | ".join(f"{v:.2f}" for v in suite[n]) + f" | {worst[n]:.2f} | "
                     f"{flown_suite[1.0][n]:.2f} | {flown_suite[1.0][n] / worst[n]:.2f} | {every[n]:.2f} | "
                     f"{flown_suite[1.0][n] / every[n]:.2f} | {flown_suite[0.0][n]:.2f} |")
    over = [n for n in names if suite[n][0] > SUITE_BAR]
    over4 = [n for n in names if suite[n][-1] > SUITE_BAR]
    lines += ["", f"Flights whose floor at T2 1 K is above the issue's {SUITE_BAR:g} %: "
              + (", ".join(over) if over else "none") + "; without T3: " + (", ".join(over4) if over4 else "none")
              + ". The floors per T2 level are the largest of the windows' own; a flight is judged by the mean over "
              "seeds of its worst window, which an estimator at the bound in every window shows above that largest "
              "floor (the mean of a maximum is not the maximum of the means), so the like-with-like floor is the "
              "expected worst window of such an estimator (`worst_window_floor`: the windows of one health nested, "
              "the later reading every frame the earlier did), and the ratio is taken against it. That floor is the "
              "bound on each window's estimate at its end; what is judged is the window's *mean* of the per-frame "
              "estimates, and an estimator at the end's bound in that mean must undo its earlier frames in its last "
              "one. An estimator at the bound at every frame (each frame's estimate from the frames up to it) shows "
              "more: the column 'every frame at the bound' (`worst_window_floor(every_frame=True)`, "
              "`window_mean_moments`: its errors nested frame by frame), per window 1-37 % above the end's floor on "
              "seed 0's suite, the most where a window is long against the time since its step or the day's last "
              "move (a drifting window's is its end's in both columns). The nine points' floor is their last 5 s's end "
              "(30-35 s after the step: 2.5 % below the every-frame one)."
              " A window whose health drifts gets the floor of an estimator told that the drift is a straight "
              "line and when it began (`drift_bound`: its level and rate unknown, every frame of the drift used): "
              "one that is not told can only do worse.", ""]
    path = out_dir / "bound.md"
    tmp = path.with_suffix(".md.tmp")
    tmp.write_text("\n".join(lines))
    tmp.replace(path)
    return path
