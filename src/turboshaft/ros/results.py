"""The result table of a run, read back from its bag with mcap_ros2's decoder (independent of
rclpy's deserializer): true against estimated health, SMC, HPP over the last 5 s of the host's
own frames, matched frame by frame (:func:`results_from_bag`)."""

from __future__ import annotations

import math

import numpy as np

from turboshaft.evaluation import metrics
from turboshaft.ros import topics
from turboshaft.ros.convert import ESTIMATED_FIELDS
from turboshaft.signals import ESTIMATED, FRAME_DT


def read_topics(path: str, names, namespace: str = "/") -> dict[str, list]:
    """The decoded messages of each topic of ``names`` (full names in the root namespace), as a
    graph in ``namespace`` recorded them (:func:`turboshaft.ros.topics.namespaced`)."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    full = {topics.namespaced(namespace, t): t for t in names}
    out = {t: [] for t in names}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _schema, channel, _message, msg in reader.iter_decoded_messages(topics=list(full)):
            out[full[channel.topic]].append(msg)
    return out


def bag_namespaces(path: str) -> list[str]:
    """The namespaces of the host graphs a bag holds (those with an engine state topic), sorted."""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    names = [c.topic for c in summary.channels.values()] if summary is not None else []
    return sorted({n[: -len(topics.STATE)] or "/" for n in names if n.endswith(topics.STATE)})


def _namespace(path: str, namespace: str | None) -> str:
    """``namespace``, or the bag's one graph's; a ValueError naming them where it holds several."""
    if namespace is not None:
        return topics.normalize_namespace(namespace)
    found = bag_namespaces(path)
    if len(found) > 1:
        raise ValueError(f"{path} holds the graphs of {', '.join(found)}: name one (--namespace)")
    return found[0] if found else "/"


def _frame(m, dt: float) -> int | None:
    """The frame index of a message's stamp, or None when the stamp is no frame instant."""
    ns = m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
    k = round(ns / (dt * 1e9))
    return k if k >= 0 and abs(ns - k * dt * 1e9) < 1e3 else None


def results_from_bag(path: str, window: float = metrics.STEADY_WINDOW, dt: float = FRAME_DT,
                     expected_frames: int | None = None, namespace: str | None = None) -> dict:
    """The result table of a run from its bag, frame by frame: the host's frames are the
    ``/engine/state`` messages at frame instants (0 .. ``expected_frames`` - 1 when given), one per
    frame; estimates and outputs count where they answer one of them, once. Everything else on
    those topics — and measurements at no host frame — is *foreign* (another publisher on the
    domain, a replay, a forged stamp), counted per topic and never averaged in. The order and the
    log times of the bag do not matter. ``namespace``: the graph's (None: the bag's one graph's,
    :func:`bag_namespaces`)."""
    msgs = read_topics(path, [topics.STATE, topics.HEALTH, topics.OUTPUT, topics.MEASUREMENTS],
                       _namespace(path, namespace))
    foreign = {t: 0 for t in (topics.STATE, topics.HEALTH, topics.OUTPUT, topics.MEASUREMENTS)}

    def by_frame(ms, topic, allowed=None) -> dict:
        out = {}
        for m in ms:
            k = _frame(m, dt)
            ok = k is not None and (expected_frames is None or k < expected_frames) and (allowed is None or k in allowed)
            if not ok or k in out:
                foreign[topic] += 1
            else:
                out[k] = m
        return out

    st = by_frame(msgs[topics.STATE], topics.STATE)
    he = by_frame(msgs[topics.HEALTH], topics.HEALTH, st)
    ou = by_frame(msgs[topics.OUTPUT], topics.OUTPUT, st)
    by_frame(msgs[topics.MEASUREMENTS], topics.MEASUREMENTS, st)
    if not st or not he:
        return {"frames_state": len(st), "frames_estimate": len(he), "foreign": foreign,
                "error": "no frames recorded"}
    k_end = max(st)
    last = [k for k in st if k * dt > k_end * dt - window + 1e-9]
    names = ESTIMATED_FIELDS
    truth = {n: getattr(st[k_end].health, n) for n in names}
    est_last = [he[k] for k in last if k in he]
    est = {n: float(np.mean([getattr(m.health, n) for m in est_last])) if est_last else float("nan") for n in names}
    d_true, d_est = [truth[n] for n in names], [est[n] for n in names]
    # the slave's own uncertainty of its last estimate (None where not known, as in bags from
    # before it was published)
    sd_end = getattr(he[max(he)], "sd", None)
    sd = {n: _known(getattr(sd_end, n)) if sd_end is not None else None for n in names}
    smc_r = float(np.mean([st[k].smc for k in last]))
    hpp_r = float(np.mean([st[k].hpp for k in last]))
    out_last = [ou[k] for k in last if k in ou]
    smc = float(np.mean([m.smc for m in out_last])) if out_last else float("nan")
    hpp = float(np.mean([m.hpp for m in out_last])) if out_last else float("nan")
    missing = sorted(set(st) - set(he))
    return {
        "frames_state": len(st), "frames_estimate": len(he),
        "missing_estimates": len(missing), "first_missing": [k * dt for k in missing[:20]],
        "D_true": truth, "D_est": est, "D_sd": sd, "E1_max_pct": metrics.e1_max_pct(d_est, d_true),
        "full_scale_err_pct": metrics.full_scale_error_pct(d_est, d_true), "SMC_r": smc_r, "SMC": smc,
        "HPP_r": hpp_r, "HPP": hpp, "E2_max_pct": metrics.e2_max_pct(smc, smc_r, hpp, hpp_r),
        "compute_us_median": float(np.median([m.compute_time for m in he.values()]) * 1e6),
        "frames_outside_envelope": sum(1 for m in he.values() if not m.in_envelope),
        "foreign": foreign,
        # sensor faults: what the host injected (its truth at the end), what the slave found (its
        # last output), and how many frames it held its estimates (bags from before have neither)
        "sensor_faults_injected": list(getattr(st[k_end], "sensor_faults", [])),
        "sensor_faults_found": list(getattr(ou[max(ou)], "sensor_faults", [])) if ou else [],
        "frames_held": sum(1 for m in ou.values() if getattr(m, "held", False)),
    }


def _known(v: float) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


def format_results(r: dict) -> str:
    if "error" in r:
        return f"result: {r['error']} ({r['frames_state']} state frames, {r['frames_estimate']} estimates)"
    alien = {t: n for t, n in r.get("foreign", {}).items() if n}
    lines = [f"frames: {r['frames_state']} from the host, {r['frames_estimate']} estimates from the slave, "
             f"{r['missing_estimates']} frames without an estimate, "
             f"{r.get('frames_outside_envelope', 0)} estimated outside the trained envelope (extrapolated; "
             "/diagnostics names the channel)",
             f"{'':12}" + "".join(f"{n:>10}" for n in ESTIMATED),
             f"{'true':12}" + "".join(f"{r['D_true'][n]:10.4f}" for n in ESTIMATED_FIELDS),
             f"{'estimated':12}" + "".join(f"{r['D_est'][n]:10.4f}" for n in ESTIMATED_FIELDS),
             *([f"{'+- 1 sd':12}" + "".join(f"{r['D_sd'][n]:10.5f}" for n in ESTIMATED_FIELDS)
                + "   (the slave's own, of its last estimate)"]
               if None not in r.get("D_sd", {None: None}).values() else []),
             f"E1_max {r['E1_max_pct']:.2f} % (paper's: relative to the true value)   "
             f"against full scale 0.03 {r['full_scale_err_pct']:.2f} %",
             f"SMC real {r['SMC_r']:.4f} adaptive {r['SMC']:.4f}   "
             f"HPP real {r['HPP_r'] / 1e3:.2f} kW adaptive {r['HPP'] / 1e3:.2f} kW   E2_max {r['E2_max_pct']:.2f} %   "
             f"estimator {r['compute_us_median']:.1f} us per frame (median)"]
    if r.get("sensor_faults_injected") or r.get("sensor_faults_found"):
        lines.append(f"sensors: injected {'; '.join(r['sensor_faults_injected']) or 'none'}; found "
                     f"{'; '.join(r['sensor_faults_found']) or 'none'}; {r.get('frames_held', 0)} frames held")
    if alien:
        lines.append("FOREIGN messages (not at one of the host's frames; left out of every figure): "
                     + ", ".join(f"{t} {n}" for t, n in alien.items()))
    return "\n".join(lines)


def format_graphs(tables: dict[str, dict]) -> str:
    """The result tables of a bag's graphs, by namespace: one alone as :func:`format_results`
    prints it, several each under its name (a twin's engines)."""
    if len(tables) == 1:
        return format_results(next(iter(tables.values())))
    return "\n\n".join(f"graph {ns}:\n{format_results(r)}" for ns, r in tables.items())


def series_from_bag(path: str, dt: float = FRAME_DT, namespace: str | None = None) -> dict:
    """The run of a bag frame by frame, for a figure: ``t`` [s] of every host frame that has an
    estimate, and at those frames the flight (``H`` [m], ``Vx`` [m/s]), the health in force and
    the estimate (``D_true``, ``D_est``: (n, 3) in :data:`~turboshaft.signals.ESTIMATED`'s
    order) with the slave's standard deviation of it (``D_sd``, NaN where not known), the real engine's SMC [1] and HPP [W] beside the onboard model's (NaN where the
    slave sent no output), whether the estimate was inside the trained envelope and whether it
    was held. Matched by stamp as :func:`results_from_bag` matches them; foreign messages are
    left out. ``namespace`` as :func:`results_from_bag` takes it."""
    msgs = read_topics(path, [topics.STATE, topics.HEALTH, topics.OUTPUT], _namespace(path, namespace))

    def by_frame(ms) -> dict:
        out = {}
        for m in ms:
            k = _frame(m, dt)
            if k is not None:
                out.setdefault(k, m)
        return out

    st, he, ou = (by_frame(msgs[t]) for t in (topics.STATE, topics.HEALTH, topics.OUTPUT))
    ks = sorted(k for k in st if k in he)
    if not ks:
        raise ValueError(f"{path}: no host frame with an estimate (is it a bag of this project's graph?)")
    nan = float("nan")
    return {
        "t": np.array([k * dt for k in ks]),
        "H": np.array([st[k].altitude for k in ks]), "Vx": np.array([st[k].forward_speed for k in ks]),
        "D_true": np.array([[getattr(st[k].health, n) for n in ESTIMATED_FIELDS] for k in ks]),
        "D_est": np.array([[getattr(he[k].health, n) for n in ESTIMATED_FIELDS] for k in ks]),
        "D_sd": np.array([[getattr(he[k].sd, n) if hasattr(he[k], "sd") else nan for n in ESTIMATED_FIELDS]
                          for k in ks]),
        "SMC_r": np.array([st[k].smc for k in ks]), "HPP_r": np.array([st[k].hpp for k in ks]),
        "SMC": np.array([ou[k].smc if k in ou else nan for k in ks]),
        "HPP": np.array([ou[k].hpp if k in ou else nan for k in ks]),
        "in_envelope": np.array([bool(he[k].in_envelope) for k in ks]),
        "held": np.array([bool(getattr(ou.get(k), "held", False)) for k in ks]),
        "method": str(he[ks[-1]].method),
    }
