"""``turboshaft bench soak``: a long lockstep run of the whole graph, recorded, and what it lost.

A hover held for ``frames`` frames (36,000 = 1,800 s simulated by default) with the shipped
estimator, recorded to a bag: frames on every topic against the frames run, resident memory of
each node after warm-up and at its end (the growth; warm-up is the first 10 % of the run and at
least :data:`WARMUP_S` of it: start-up is not growth; a run too short to have a minute after
it reports no growth), the
diagnostics' rate in wall time and per simulated second. It measures and prints; it asserts
nothing.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from turboshaft.ros import topics

#: wall seconds of a run that are start-up, at least (model loading, discovery, the first solves)
WARMUP_S = 15.0
#: wall seconds after warm-up a growth figure needs
MIN_MEASURED_S = 60.0


def run(frames: int = 36000, log=print, domain_id: int | None = None) -> dict:
    from turboshaft.ros.bag import read_partial
    from turboshaft.ros.launch import run as launch
    from turboshaft.ros.qos import PER_FRAME

    duration = frames * 0.05
    with tempfile.TemporaryDirectory(prefix="turboshaft-soak-") as tmp:
        scen = Path(tmp) / "soak.toml"
        scen.write_text(f'name = "soak"\ndescription = "hover held for {duration:g} s"\nduration = {duration}\n')
        bag = Path(tmp) / "soak.mcap"
        log(f"soak: {frames} lockstep frames ({duration:g} s simulated), recorded ...")
        out = launch(str(scen), str(bag), 0.0, domain_id=domain_id, timeout=max(600.0, frames / 50.0), log=log)
        counts: dict[str, int] = {}
        for topic, _s, _r in read_partial(str(bag)):
            counts[topic] = counts.get(topic, 0) + 1
    expected = frames + 1
    growth = {}
    for name, series in out["rss_series_mib"].items():
        if not series:
            continue
        t_end = series[-1][0]
        start = max(0.1 * t_end, WARMUP_S)
        k = next((i for i, (t, _m) in enumerate(series) if t >= start), None)
        if k is None or t_end - series[k][0] < MIN_MEASURED_S:
            growth[name] = {"at_10pct_mib": None, "end_mib": series[-1][1], "growth_mib": None}
            continue
        growth[name] = {"at_10pct_mib": series[k][1], "end_mib": series[-1][1],
                        "growth_mib": series[-1][1] - series[k][1]}
    diag = counts.get(topics.DIAGNOSTICS, 0)
    return {
        "frames": frames, "expected_per_topic": expected, "status": out["status"], "reason": out["reason"],
        "wall_s": out["wall_s"], "frames_per_s": expected / out["wall_s"],
        "messages": counts, "lost": {t: expected - counts.get(t, 0) for t in PER_FRAME},
        "rss": growth, "peak_rss_mib": out["peak_rss_mib"],
        "diagnostics": {"messages": diag, "per_wall_s": diag / out["wall_s"], "per_simulated_s": diag / duration},
    }


def format_table(r: dict) -> str:
    lines = [f"soak: {r['frames']} lockstep frames ({r['frames'] * 0.05:g} s simulated) in {r['wall_s']:.0f} s "
             f"({r['frames_per_s']:.0f} frames/s), outcome {r['status']} {r['reason']}",
             "  lost per topic: " + ", ".join(f"{t} {n}" for t, n in r["lost"].items())]
    for name, g in r["rss"].items():
        if g["growth_mib"] is None:
            lines.append(f"  {name:<9} RSS {g['end_mib']:6.1f} MiB at the end (run too short for a growth figure: it "
                         f"needs {MIN_MEASURED_S:g} s after {WARMUP_S:g} s of warm-up)")
            continue
        lines.append(f"  {name:<9} RSS {g['at_10pct_mib']:6.1f} MiB after warm-up -> {g['end_mib']:6.1f} MiB at the "
                     f"end (growth {g['growth_mib']:+.1f} MiB)")
    d = r["diagnostics"]
    lines.append(f"  diagnostics: {d['messages']} messages, {d['per_wall_s']:.2f} per wall second, "
                 f"{d['per_simulated_s']:.3f} per simulated second")
    return "\n".join(lines)
