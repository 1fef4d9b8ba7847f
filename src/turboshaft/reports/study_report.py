"""What a study shows: per method, E1 (the paper's: relative to the true value) and E2 over
H x Vx, E1 against each deterioration, the spread over sensor seeds, the fraction of cases
within 1 % and 2 %, and the worst cases with the command that reruns each one alone.

The paper's E1 divides by the true deterioration, so a case whose true D is small (0.001 of a
0.03 full scale) has a large E1 for an error that is small on the full scale: every map of E1
is shown beside the error against full scale 0.03, which has no such blow-up.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from turboshaft.estimation.interface import ESTIMATED
from turboshaft.reports import save_figure

#: cells of the H x Vx maps
GRID = (5, 5)
#: the paper's case points all have every |D| >= 0.01: the like-with-like subset of a study
PAPER_LIKE_MIN_D = 0.01


def _plain_log_ticks(ax) -> None:
    """Log-axis ticks as plain numbers (0.5, 1, 2, 10), not "2x10^0"."""
    from matplotlib.ticker import FuncFormatter

    fmt = FuncFormatter(lambda v, _pos: f"{v:g}")
    ax.yaxis.set_major_formatter(fmt)
    ax.yaxis.set_minor_formatter(FuncFormatter(lambda v, _pos: f"{v:g}" if f"{v:g}"[0] in "25" else ""))


def _flight_of(row: dict) -> dict:
    """The real-flight dimensions of a stored row (absent or NaN in a study without them)."""
    out = {}
    m = row.get("mass")
    if m is not None and not math.isnan(m):
        out["mass"] = m
    for k in ("delta_T", "climb_rate"):
        v = row.get(k)
        if v is not None and not math.isnan(v):
            out[k] = v
    return out


def _by_method(rows: list[dict], ok_only: bool = False) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for r in rows:
        if ok_only and r.get("error"):
            continue
        out.setdefault(r["method"], []).append(r)
    return out


def _pct(values, q) -> float:
    v = np.asarray([x for x in values if math.isfinite(x)], float)
    return float(np.percentile(v, q)) if len(v) else math.nan


def summarize(rows: list[dict], spec) -> dict:
    """Per method: E1 and full-scale error (mean, median, p95, worst, fraction within 1 % and
    2 %), E2 (p95, worst), the spread of E1 over the seeds of a case (mean of per-case std),
    where in the envelope E1 is worst (the H x Vx cell with the largest mean), and the worst cases."""
    from turboshaft.studies.study import StudyCase

    out = {}
    for method, every in sorted(_by_method(rows).items()):
        rs = [r for r in every if not r.get("error")]
        failed = [r for r in every if r.get("error")]
        if not rs:
            out[method] = {"rows": len(every), "failed": len(failed), "first_failure": failed[0]["error"]}
            continue
        e1 = np.array([r["E1_max_pct"] for r in rs])
        fs = np.array([r["full_scale_err_pct"] for r in rs])
        e2 = np.array([r["E2_max_pct"] for r in rs])
        per_case: dict[int, list[float]] = {}
        for r in rs:
            per_case.setdefault(r["case_id"], []).append(r["E1_max_pct"])
        seed_std = float(np.mean([np.std(v) for v in per_case.values()])) if per_case else math.nan
        like = np.array([r["E1_max_pct"] for r in rs if min(abs(r[k]) for k in ESTIMATED) >= PAPER_LIKE_MIN_D])
        # where it does worst: by the full-scale error (a mean of the paper's E1 is ruled by the
        # few cases whose true D is near 0)
        cells = _cells(rs, "full_scale_err_pct", np.mean)
        i, j = np.unravel_index(np.nanargmax(cells["value"]), cells["value"].shape)
        e1_cell = _cells(rs, "E1_max_pct", np.median)["value"][i, j]
        worst = sorted(rs, key=lambda r: -r["E1_max_pct"])[:10]
        out[method] = {
            "rows": len(every), "failed": len(failed),
            "failures": [{"case_id": r["case_id"], "seed": r["seed"], "H": r["H"], "Vx": r["Vx"], "error": r["error"]}
                         for r in failed[:10]],
            "E1_mean": float(np.mean(e1)), "E1_median": float(np.median(e1)), "E1_p95": _pct(e1, 95),
            "E1_worst": float(np.max(e1)), "within_1pct": float(np.mean(e1 <= 1.0)),
            "within_2pct": float(np.mean(e1 <= 2.0)),
            "fs_mean": float(np.mean(fs)), "fs_p95": _pct(fs, 95), "fs_worst": float(np.max(fs)),
            "fs_within_1pct": float(np.mean(fs <= 1.0)),
            "E2_p95": _pct(e2, 95), "E2_worst": float(np.max(e2)),
            "E1_seed_std_mean": seed_std,
            "paper_like_rows": int(len(like)),
            "paper_like_E1_mean": float(np.mean(like)) if len(like) else math.nan,
            "paper_like_E1_worst": float(np.max(like)) if len(like) else math.nan,
            "paper_like_within_2pct": float(np.mean(like <= 2.0)) if len(like) else math.nan,
            "worst_cell": {"H": [float(cells["H"][i]), float(cells["H"][i + 1])],
                           "Vx": [float(cells["Vx"][j]), float(cells["Vx"][j + 1])],
                           "fs_mean": float(cells["value"][i, j]), "E1_median": float(e1_cell)},
            "worst_cases": [{
                "case_id": r["case_id"], "seed": r["seed"], "H": r["H"], "Vx": r["Vx"],
                "D_true": {k: r[k] for k in ESTIMATED}, "D_est": {k: r[f"est_{k}"] for k in ESTIMATED},
                "E1_max_pct": r["E1_max_pct"], "full_scale_err_pct": r["full_scale_err_pct"],
                "rerun": StudyCase(r["case_id"], r["H"], r["Vx"], tuple(r[k] for k in ESTIMATED),
                                     **_flight_of(r)).rerun_command(
                    method, r["seed"], spec.duration)} for r in worst],
        }
    return out


def _cells(rs: list[dict], column: str, reduce) -> dict:
    from turboshaft.studies.study import ranges

    r = ranges()
    He = np.linspace(*r["H"], GRID[0] + 1)
    Ve = np.linspace(*r["Vx"], GRID[1] + 1)
    value = np.full(GRID, np.nan)
    H = np.array([x["H"] for x in rs])
    V = np.array([x["Vx"] for x in rs])
    y = np.array([x[column] for x in rs])
    hi = np.clip(np.searchsorted(He, H, side="right") - 1, 0, GRID[0] - 1)
    vi = np.clip(np.searchsorted(Ve, V, side="right") - 1, 0, GRID[1] - 1)
    for i in range(GRID[0]):
        for j in range(GRID[1]):
            sel = (hi == i) & (vi == j) & np.isfinite(y)
            if sel.any():
                value[i, j] = reduce(y[sel])
    return {"H": He, "Vx": Ve, "value": value}


def figures(rows: list[dict], spec, folder: Path) -> list[Path]:
    """The PNG figures of the report, written into ``folder``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    by = _by_method(rows, ok_only=True)
    methods = sorted(by)
    paths = []
    # maps over H x Vx: mean E1, worst E1, mean full-scale error, worst E2 per cell
    panels = (("E1_max_pct", np.median, "median E1 [%]"),
              ("E1_max_pct", lambda v: 100.0 * np.mean(v <= 2.0), "cases with E1 <= 2 % [%]"),
              ("full_scale_err_pct", np.mean, "mean error / full scale [%]"), ("E2_max_pct", np.max, "worst E2 [%]"))
    fig, axes = plt.subplots(len(methods), len(panels), figsize=(4.2 * len(panels), 3.3 * len(methods)),
                             squeeze=False, constrained_layout=True)
    for a, m in enumerate(methods):
        for b, (col, red, title) in enumerate(panels):
            c = _cells(by[m], col, red)
            ax = axes[a][b]
            share = title.startswith("cases")
            vmax = 100.0 if share else None
            im = ax.pcolormesh(c["Vx"], c["H"], c["value"], cmap="viridis_r" if share else "viridis", vmin=0.0,
                               vmax=vmax)
            for i in range(GRID[0]):
                for j in range(GRID[1]):
                    v = c["value"][i, j]
                    if math.isfinite(v):
                        ax.text(0.5 * (c["Vx"][j] + c["Vx"][j + 1]), 0.5 * (c["H"][i] + c["H"][i + 1]), f"{v:.1f}",
                                ha="center", va="center", fontsize=7, color="w")
            ax.set_title(f"{m}: {title}", fontsize=9)
            ax.set_xlabel("Vx [m/s]")
            ax.set_ylabel("H [m]")
            fig.colorbar(im, ax=ax)
    p = folder / "study_maps.png"
    save_figure(fig, p, dpi=110)
    paths.append(p)
    # E1 against each deterioration
    fig, axes = plt.subplots(1, len(ESTIMATED), figsize=(4.6 * len(ESTIMATED), 3.6), constrained_layout=True)
    for ax, k in zip(axes, ESTIMATED):
        for m in methods:
            ax.scatter([r[k] for r in by[m]], [r[f"E1_{k}_pct"] for r in by[m]], s=6, alpha=0.5, label=m)
        ax.set_yscale("log")
        _plain_log_ticks(ax)
        ax.axhline(2.0, color="k", lw=0.7, ls="--")
        ax.set_xlabel(f"true {k}")
        ax.set_ylabel(f"E1 of {k} [%] (log)")
    axes[0].legend(fontsize=8)
    p = folder / "study_e1_vs_deterioration.png"
    save_figure(fig, p, dpi=110)
    paths.append(p)
    # distributions: E1 and full-scale error per method, and the spread over seeds per case
    fig, axes = plt.subplots(1, 3, figsize=(14, 3.8), constrained_layout=True)
    axes[0].boxplot([[r["E1_max_pct"] for r in by[m]] for m in methods], tick_labels=methods, whis=(5, 95))
    axes[0].set_yscale("log")
    _plain_log_ticks(axes[0])
    axes[0].set_ylabel("E1 [%] (log; whiskers 5-95 %)")
    axes[1].boxplot([[r["full_scale_err_pct"] for r in by[m]] for m in methods], tick_labels=methods, whis=(5, 95))
    axes[1].set_ylabel("error / full scale [%]")
    spreads = []
    for m in methods:
        per: dict[int, list[float]] = {}
        for r in by[m]:
            per.setdefault(r["case_id"], []).append(r["E1_max_pct"])
        spreads.append([np.std(v) for v in per.values() if len(v) > 1] or [0.0])
    axes[2].boxplot(spreads, tick_labels=methods, whis=(5, 95))
    axes[2].set_yscale("symlog", linthresh=0.1)
    _plain_log_ticks(axes[2])
    axes[2].set_ylabel("std of E1 over the seeds of a case [%]")
    p = folder / "study_distributions.png"
    save_figure(fig, p, dpi=110)
    paths.append(p)
    return paths


def write_report(rows: list[dict], spec, folder: str | Path, study_folder: str | Path, wall_s: float | None = None,
                 executor: str | None = None) -> dict[str, Path]:
    """``study.md``, ``study.json`` and the figures in ``folder``."""
    from turboshaft.fileio import atomic_output

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    summary = summarize(rows, spec)
    pngs = figures(rows, spec, folder)
    lines = [
        "# Envelope study",
        "",
        f"{spec.n_cases} cases ({spec.design} design, seed {spec.design_seed}) over H 0-1000 m, Vx 0-50 m/s, "
        f"D_com, D_gas in [-0.03, 0], D_pow in [0, 0.03]; deterioration at t = 5 s, {spec.duration:g} s per case, "
        f"judged on the last 5 s; {spec.seeds} sensor seeds per case; methods {', '.join(spec.methods)}. "
        f"{len(rows)} rows (`{study_folder}`)" + (f"; {wall_s / 60:.1f} min on {executor}." if wall_s else "."),
        "",
        "E1 is the paper's (relative to the true value): it grows without bound as the true D goes to 0, "
        "so the error against full scale 0.03 is shown beside it.",
        "",
        "| method | rows (failed) | E1 mean | E1 median | E1 p95 | E1 worst | within 1 % | within 2 % | fs mean | "
        "fs p95 | fs worst | E2 p95 | E2 worst | E1 std over seeds | worst H x Vx cell (mean fs; median E1) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for m, s in summary.items():
        if "E1_mean" not in s:
            lines.append(f"| {m} | {s['rows']} ({s['failed']}) | every row failed: {s['first_failure']} |")
            continue
        c = s["worst_cell"]
        lines.append(f"| {m} | {s['rows']} ({s['failed']}) | {s['E1_mean']:.2f} | {s['E1_median']:.2f} | {s['E1_p95']:.2f} | {s['E1_worst']:.1f} | "
                     f"{100 * s['within_1pct']:.0f} % | {100 * s['within_2pct']:.0f} % | {s['fs_mean']:.2f} | "
                     f"{s['fs_p95']:.2f} | {s['fs_worst']:.2f} | {s['E2_p95']:.3f} | {s['E2_worst']:.3f} | "
                     f"{s['E1_seed_std_mean']:.2f} | H {c['H'][0]:.0f}-{c['H'][1]:.0f} m, Vx {c['Vx'][0]:.0f}-"
                     f"{c['Vx'][1]:.0f} m/s: {c['fs_mean']:.2f}; {c['E1_median']:.1f} |")
    lines += ["", "All figures in %. Like with like: the paper's points all have every |D| >= "
              f"{PAPER_LIKE_MIN_D:g}; over the cases of this study that do too:", "",
              "| method | cases x seeds | E1 mean | E1 worst | within 2 % |", "|---|---|---|---|---|"]
    for m, s in summary.items():
        if s.get("paper_like_rows"):
            lines.append(f"| {m} | {s['paper_like_rows']} | {s['paper_like_E1_mean']:.2f} | "
                         f"{s['paper_like_E1_worst']:.2f} | {100 * s['paper_like_within_2pct']:.0f} % |")
    lines.append("")
    lines += [f"![{p.stem}]({p.name})" for p in pngs]
    lines += ["", "## Worst cases (rerun one alone with its command)", ""]
    for m, s in summary.items():
        if "worst_cases" not in s:
            continue
        lines.append(f"### {m}")
        lines.append("")
        lines.append("| case | seed | H | Vx | D true | D estimated | E1 % | fs % | command |")
        lines.append("|---|---|---|---|---|---|---|---|---|")
        for w in s["worst_cases"][:5]:
            dt = ", ".join(f"{v:+.4f}" for v in w["D_true"].values())
            de = ", ".join(f"{v:+.4f}" for v in w["D_est"].values())
            lines.append(f"| {w['case_id']} | {w['seed']} | {w['H']:.0f} | {w['Vx']:.1f} | {dt} | {de} | "
                         f"{w['E1_max_pct']:.1f} | {w['full_scale_err_pct']:.2f} | `{w['rerun']}` |")
        lines.append("")
    failures = [(m, f) for m, s in summary.items() for f in s.get("failures", [])]
    if failures:
        lines += ["## Cases that failed", "", "| method | case | seed | H | Vx | reason |", "|---|---|---|---|---|---|"]
        lines += [f"| {m} | {f['case_id']} | {f['seed']} | {f['H']:.0f} | {f['Vx']:.1f} | {f['error']} |"
                  for m, f in failures]
        lines.append("")
    md = folder / "study.md"
    with atomic_output(md, "w") as f:
        f.write("\n".join(lines) + "\n")
    js = folder / "study.json"
    with atomic_output(js, "w") as f:
        json.dump({"spec": spec.to_json(), "summary": summary, "wall_s": wall_s, "executor": executor}, f, indent=1)
    return {"markdown": md, "json": js, **{p.stem: p for p in pngs}}
