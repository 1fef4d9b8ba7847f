"""The figure of a recorded run (``turboshaft results BAG --plot PNG``): the health in force
against the slave's estimate, the real engine's SMC and HPP against the onboard model's, and the
flight — from any bag the project records, live or replayed
(:func:`turboshaft.ros.results.series_from_bag`)."""

from __future__ import annotations

import numpy as np

from turboshaft.reports import finish_grid
from turboshaft.signals import ESTIMATED


def plot_bag(s: dict, path: str, title: str = "") -> None:
    """Draw the series ``s`` of :func:`~turboshaft.ros.results.series_from_bag` to ``path``
    (without ``D_true``, ``SMC_r``, ``HPP_r``, as for a recorded flight: the estimates alone)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = s["t"]
    fig, ax = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for j, name in enumerate(ESTIMATED):
        a = ax.flat[j]
        if "D_true" in s:                    # a recorded flight has no truth
            a.plot(t, s["D_true"][:, j], "k", lw=1.2, label="true")
        a.plot(t, s["D_est"][:, j], f"C{j}", lw=0.9, label=f"estimated ({s['method']})" if s["method"] else "estimated")
        sd = s.get("D_sd")
        if sd is not None and np.isfinite(sd[:, j]).any():
            a.fill_between(t, s["D_est"][:, j] - 2 * sd[:, j], s["D_est"][:, j] + 2 * sd[:, j], color=f"C{j}",
                           alpha=0.2, lw=0, label="+- 2 sd (the slave's own)")
        out = ~s["in_envelope"]
        if out.any():
            a.plot(t[out], s["D_est"][out, j], "rx", ms=3, label="outside the trained envelope")
        held = s["held"]
        if held.any():
            a.fill_between(t, 0, 1, where=held, color="orange", alpha=0.15, transform=a.get_xaxis_transform(),
                           label="held (sensor fault suspected)")
        a.set_ylabel(f"{name} [1]")
    if "SMC_r" in s:
        ax[1, 1].plot(t, s["SMC_r"], "k", lw=1.2, label="real engine")
    ax[1, 1].plot(t, s["SMC"], "C4", lw=0.9, label="onboard model")
    ax[1, 1].set_ylabel("SMC [1]")
    if "HPP_r" in s:
        ax[2, 0].plot(t, s["HPP_r"] / 1e3, "k", lw=1.2, label="real engine")
    ax[2, 0].plot(t, s["HPP"] / 1e3, "C5", lw=0.9, label="onboard model")
    ax[2, 0].set_ylabel("HPP [kW]")
    ax[2, 1].plot(t, s["H"], "C7", label="H [m]")
    ax[2, 1].set_ylabel("H [m]")
    if np.ptp(s["H"]) < 10.0:               # a level flight: a 100 m window around it, not a 1 mm one
        ax[2, 1].set_ylim(s["H"].min() - 50.0, s["H"].max() + 50.0)
    av = ax[2, 1].twinx()
    av.plot(t, s["Vx"], "k--", lw=0.8, label="Vx [m/s]")
    av.set_ylabel("Vx [m/s]")
    av.legend(fontsize=7, loc="lower right")
    finish_grid(fig, ax, title, path)
