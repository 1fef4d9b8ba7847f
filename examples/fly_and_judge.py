"""Fly a flight and judge it: the host plant flies a scenario, the adaptive model estimates the
engine's health frame by frame, and the flight is judged as `turboshaft case --scenario` judges it.

    .venv/bin/python examples/fly_and_judge.py [SCENARIO]      # default: examples/t45_bias.toml; about 5 s

SCENARIO is a built-in flight (``hot_heavy_climb``, ``descent_cruise``, ... — the suite in
``src/turboshaft/data/flights/``) or a TOML file. Printed: each judged window's E1 (the paper's,
of the mean estimate), the onboard model's worst HPP and SMC errors against the real engine, and
— when the scenario breaks a sensor — what the sensor validation found and how soon.
"""

import sys
from pathlib import Path

from turboshaft.control.scenario import get
from turboshaft.studies.flights import fly

HERE = Path(__file__).resolve().parent


def main(scenario: str = str(HERE / "t45_bias.toml"), method: str = "mrr", seed: int = 0) -> int:
    sc = get(scenario)
    r = fly(sc, method, seed=seed)
    print(f"{sc.name} ({sc.duration:.0f} s) with {method}, seed {seed}: {sc.description}")
    for w in r["windows"]:
        print(f"  window {w['from']:5.1f}-{w['to']:5.1f} s: E1 {w['E1_max_pct']:.2f} %")
    print(f"  onboard model, per frame: HPP error max {r['HPP_err_max_pct']:.2f} %, SMC error max "
          f"{r['SMC_err_max_pct']:.2f} %")
    f = r["faults"]
    if f.get("fault") not in (None, "", "none"):
        print(f"  sensor fault {f['fault']} at {f['onset']:g} s: found {f['found']}, isolated after "
              f"{f['isolated_s']:.2f} s; after it E1 {f['E1_pct']:.2f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
