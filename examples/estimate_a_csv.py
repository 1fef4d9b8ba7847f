"""Estimate a recorded flight: a data recorder's CSV, its own column names and units, through the
adaptive model — what `turboshaft estimate` does, in Python.

    .venv/bin/python examples/estimate_a_csv.py [OUT_DIR]      # about 10 s

1. The host plant flies the paper's Fig. 7 case (40 s in hover; the engine deteriorated at 5 s)
   and writes what a flight recorder would: its sensors in feet, knots, psia, kPa, degC and degF,
   time in milliseconds, under the recorder's names (``OUT_DIR/recorder.csv``).
2. ``examples/columns.toml`` says which column is which channel and in what unit.
3. Every frame goes through the adaptive model; the last 5 s of the estimates are printed beside
   the health the plant flew. The same from the shell:

    turboshaft estimate OUT_DIR/recorder.csv --columns examples/columns.toml --out OUT_DIR/estimates.csv
"""

import csv
import sys
from pathlib import Path

import numpy as np

from turboshaft.adaptive import AdaptiveModel
from turboshaft.control.scenario import get
from turboshaft.plant import Plant
from turboshaft.recorded import ColumnMap, estimate, frames, read_table
from turboshaft.sensors import SensorModel
from turboshaft.signals import ESTIMATED

HERE = Path(__file__).resolve().parent
#: the recorder's column of each channel and how it turns SI into the recorder's unit
RECORDER = {
    "H": ("ALT_FT", lambda v: v / 0.3048), "Vx": ("TAS_KT", lambda v: v * 3600.0 / 1852.0),
    "Ng": ("NG_PCT", lambda v: v), "Np": ("NP_PCT", lambda v: v),
    "p3": ("P3_PSIA", lambda v: v / 6894.757293168), "p44": ("P44_KPA", lambda v: v / 1e3),
    "T44": ("T44_DEGC", lambda v: v - 273.15), "T45": ("MGT_DEGC", lambda v: v - 273.15),
    "T2": ("T2_DEGC", lambda v: v - 273.15), "T3": ("T3_DEGF", lambda v: v * 1.8 - 459.67),
    "Wf": ("WF_PPH", lambda v: v * 3600.0 / 0.45359237), "Ng2": ("NG2_PCT", lambda v: v),
    "torque": ("TQ_FTLB", lambda v: v / 1.3558179483314004),
}


def record(out: Path) -> np.ndarray:
    """Fly fig7 and write the recorder's CSV; returns the health the plant flew at the end."""
    plant = Plant(get("fig7"), SensorModel(seed=0))
    flown = [plant.frame, *plant.run()]
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["TIME_MS", *(col for col, _ in RECORDER.values())])
        for fr in flown:
            w.writerow([round(fr.t * 1e3, 3), *(to(fr.measurements[ch]) for ch, (_, to) in RECORDER.items())])
    return np.array([flown[-1].state.health[n] for n in ESTIMATED])


def main(out_dir: str = "out/examples") -> int:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    truth = record(out / "recorder.csv")
    fr = frames(read_table(out / "recorder.csv"), ColumnMap.load(HERE / "columns.toml"))
    rows = estimate(fr, AdaptiveModel(method="mrr"))
    last = np.array([[r[n] for n in ESTIMATED] for r in rows if r["t_s"] > fr.t[-1] - 5.0])
    print(f"{len(rows)} frames of {out / 'recorder.csv'}, {sum(bool(r['refused']) for r in rows)} refused")
    for n, d_true, d_est in zip(ESTIMATED, truth, last.mean(axis=0)):
        print(f"  {n}: flown {d_true:+.4f}, estimated {d_est:+.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
