"""The figure of a host-plant run (``turboshaft simulate --plot``): speeds, fuel, the flight,
temperatures, power against the rotor's demand, SMC and the health in force."""

from __future__ import annotations

from turboshaft.reports import finish_grid


def plot(rows: list[dict], path: str, title: str = "") -> None:
    """Draw ``rows`` (:meth:`turboshaft.plant.PlantFrame.row` records) to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = [r["t"] for r in rows]
    fig, ax = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    ax[0, 0].plot(t, [r["Np"] for r in rows], label="Np")
    ax[0, 0].plot(t, [r["meas_Np"] for r in rows], lw=0.5, alpha=0.6, label="Np measured")
    ax[0, 0].axhspan(99, 101, color="g", alpha=0.08, label="±1 %")
    ax[0, 0].set_ylabel("Np [%]")
    ax[0, 1].plot(t, [r["Ng"] for r in rows], color="C1", label="Ng")
    ax[0, 1].set_ylabel("Ng [%]")
    # the flight the scenario flies, beside the engine's answer to it
    axv = ax[0, 1].twinx()
    axv.plot(t, [r["Vx"] for r in rows], "k--", lw=0.8, label="Vx [m/s]")
    axv.set_ylabel("Vx [m/s]")
    axv.legend(fontsize=7, loc="lower right")
    ax[1, 0].plot(t, [r["Wf"] * 1e3 for r in rows], color="C2", label="Wf")
    ax[1, 0].set_ylabel("Wf [g/s]")
    axh = ax[1, 0].twinx()
    axh.plot(t, [r["H"] for r in rows], "k:", lw=0.8, label="H [m]")
    axh.set_ylabel("H [m]")
    hs = [r["H"] for r in rows]
    if max(hs) - min(hs) < 10.0:              # a level flight: a 100 m window around it, not a 1 mm one
        axh.set_ylim(min(hs) - 50.0, max(hs) + 50.0)
    axh.legend(fontsize=7, loc="lower right")
    ax[1, 1].plot(t, [r["T44"] for r in rows], label="T44 (PT inlet)")
    ax[1, 1].plot(t, [r["T45"] for r in rows], label="T45 (PT outlet)")
    ax[1, 1].set_ylabel("T [K]")
    ax[2, 0].plot(t, [r["power"] / 1e3 for r in rows], label="shaft power")
    ax[2, 0].plot(t, [r["HPP"] / 1e3 for r in rows], "--", label="HPP (rotor demand)")
    ax[2, 0].set_ylabel("power [kW]")
    ax[2, 1].plot(t, [r["SMC"] for r in rows], color="C4", label="SMC")
    ax2 = ax[2, 1].twinx()
    for name, c in (("D_com", "C0"), ("D_gas", "C1"), ("D_pow", "C2")):
        ax2.plot(t, [r[name] for r in rows], c, lw=1, ls=":", label=name)
    ax2.set_ylabel("health [1]")
    ax[2, 1].set_ylabel("SMC [1]")
    ax2.legend(fontsize=7, loc="lower right")
    finish_grid(fig, ax, title, path)
