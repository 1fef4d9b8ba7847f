"""``turboshaft bench ros``: the node graph's timing and memory.

* latency: a measurement frame published by this process to the slave (a separate process)
  until its estimate arrives back here — a round trip, so an upper bound on publication of
  the frame to publication of its estimate (target p99 <= 2.5 ms); the slave's own estimator
  time is reported beside it;
* lockstep frame rate: each frame sent from the callback of the last estimate, as the host
  does, none lost (target >= 600/s);
* the same round trips to a slave running :data:`BASELINE_METHOD` (the level-line estimator,
  the default before the tracking gain, its onboard model in steady balance): the default's
  per-frame cost against it, same run, the two alternated for :data:`ROUNDS` rounds and the
  best round of each kept (issue 20: within 1.2x);
* resident memory of host, slave and recorder during a lockstep Fig. 7 run.
"""

from __future__ import annotations

import sys

from turboshaft.bench.timing import target

#: the slave's method the default is compared with, same run
BASELINE_METHOD = "mrr-level"
#: rounds of the two, alternated (the best round of each is reported)
ROUNDS = 2


def _frames(n: int) -> list[dict]:
    from turboshaft.control.scenario import get
    from turboshaft.plant import Plant

    p = Plant(get("fig7"))
    return [p.frame.measurements] + [f.measurements for f, _ in zip(p.run(), range(n - 1))]


def run(n_frames: int = 600, log=print, domain_id: int | None = None, rounds: int = ROUNDS) -> dict:
    """The figures of the module docstring over ``n_frames`` frames of Fig. 7, on ROS domain
    ``domain_id`` (None: a free one), the slave and its baseline alternated for ``rounds``."""
    if rounds < 1:
        raise ValueError(f"rounds must be at least 1, got {rounds!r}")
    from turboshaft.ros.domain import choose_domain
    from turboshaft.ros.latency import lockstep
    from turboshaft.ros.launch import run as launch

    domain = choose_domain(domain_id, log=log)
    log(f"computing {n_frames} frames of the Fig. 7 case ...")
    frames = _frames(n_frames)
    log(f"baseline: lockstep round trips to an echo node (no estimator) on ROS_DOMAIN_ID={domain} ...")
    echo = lockstep(domain, frames, [sys.executable, "-m", "turboshaft.ros.latency", "echo"])
    slave = [sys.executable, "-m", "turboshaft.ros.slave", "--ros-args", "-p", "wait_subscribers:=1"]
    runs: dict[str, list] = {"default": [], "baseline": []}
    for r in range(rounds):      # alternated, the best of each kept: a shared machine drifts between runs
        log(f"lockstep round trips to the slave, round {r + 1} of {rounds} (the first 20 frames warm up and are "
            "not timed) ...")
        runs["default"].append(lockstep(domain, frames, slave))
        log(f"the same round trips to a slave running {BASELINE_METHOD} (the earlier default) ...")
        runs["baseline"].append(lockstep(domain, frames, [*slave, "-p", f"method:={BASELINE_METHOD}"]))
    sl, base = (min(v, key=lambda x: x["latency_ms"]["median"]) for v in runs.values())
    out = {"latency_ms": sl["latency_ms"], "slave_estimator_us": sl["estimator_us"],
           "baseline_method": BASELINE_METHOD, "baseline_latency_ms": base["latency_ms"],
           "baseline_estimator_us": base["estimator_us"], "baseline_frames_per_s": base["frames_per_s"],
           "latency_ratio_to_baseline": sl["latency_ms"]["median"] / base["latency_ms"]["median"],
           "estimator_ratio_to_baseline": sl["estimator_us"]["median"] / base["estimator_us"]["median"],
           "lockstep_frames_per_s": sl["frames_per_s"], "frames_lost": sl["frames_lost"],
           "slave_rss_mib": sl["slave_rss_mib"], "echo_latency_ms": echo["latency_ms"],
           "echo_frames_per_s": echo["frames_per_s"], "echo_frames_lost": echo["frames_lost"],
           "latency_ratio_to_echo": sl["latency_ms"]["median"] / echo["latency_ms"]["median"]}
    log("lockstep Fig. 7 run of the whole graph (memory) ...")
    g = launch("fig7", "build/bench_ros.mcap", 0.0, log=lambda m: None)
    out["graph_peak_rss_mib"] = g["peak_rss_mib"]
    out["graph_fig7_wall_s"] = g["wall_s"]
    out["graph_frames_per_s"] = 800 / g["wall_s"]
    return out


def format_table(r: dict) -> str:
    lat = r["latency_ms"]
    return "\n".join([
        "ROS benchmark",
        f"  frame -> estimate round trip: median {lat['median']:.2f} ms, p99 {lat['p99']:.2f} ms, max {lat['max']:.2f} ms "
        f"over {lat['frames']} frames {target(lat['p99'], 2.5, 'ms p99')}",
        f"  slave estimator per frame: median {r['slave_estimator_us']['median']:.1f} us, p99 "
        f"{r['slave_estimator_us']['p99']:.1f} us",
        f"  lockstep rate: {r['lockstep_frames_per_s']:.0f} frames/s, {r['frames_lost']} lost "
        f"{target(r['lockstep_frames_per_s'], 600, 'frames/s', at_least=True)}",
        f"  baseline, an echo node with no estimator (same run): median {r['echo_latency_ms']['median']:.2f} ms, "
        f"p99 {r['echo_latency_ms']['p99']:.2f} ms, {r['echo_frames_per_s']:.0f} frames/s; slave/echo median "
        f"{r['latency_ratio_to_echo']:.2f}x",
        f"  slave running {r['baseline_method']} (the earlier default, same run): round trip median "
        f"{r['baseline_latency_ms']['median']:.2f} ms, estimator median {r['baseline_estimator_us']['median']:.1f} us, "
        f"{r['baseline_frames_per_s']:.0f} frames/s; the default against it: round trip "
        f"{r['latency_ratio_to_baseline']:.2f}x, estimator {r['estimator_ratio_to_baseline']:.2f}x",
        f"  whole graph, Fig. 7 lockstep incl. start-up: {r['graph_fig7_wall_s']:.1f} s "
        f"({r['graph_frames_per_s']:.0f} frames/s overall)",
        "  peak resident memory: " + ", ".join(f"{k} {v:.0f} MiB" for k, v in r["graph_peak_rss_mib"].items()),
    ])
