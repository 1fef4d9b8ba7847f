"""Train an MRR-LSSVR health estimator on your own data, save it, and fly it as the slave would.

    .venv/bin/python examples/train_on_your_data.py [OUT_DIR]     # about 5 s

"Your data" here are steady states of this project's engine at random flight conditions and
deteriorations — written to ``OUT_DIR/my_samples.csv`` as a test cell or your own engine model
would give them: the paper's eight measured channels and the health in force. From that file:

1. fit a multi-output recursive reduced LSSVR (the paper's Eqs. 11-20) with the paper's kernel
   and gamma, Q support vectors chosen greedily;
2. save it as a model file (npz + JSON metadata, checksummed, no pickle) and load it back;
3. fly the paper's Fig. 7 case with it as a level-line method (``mrr-level``'s filter and
   onboard model) and print the paper's E1 — the same as
   ``turboshaft case fig7 --method mrr-level --model-file OUT_DIR/my_estimator.npz``.
"""

import csv
import sys
from pathlib import Path

import numpy as np

from turboshaft.engine import FlightCondition, Health, TurboshaftEngine
from turboshaft.errors import TurboshaftError
from turboshaft.helicopter import required_power
from turboshaft.learning import MRRLSSVR, load_model
from turboshaft.signals import ESTIMATED, PAPER_INPUTS, UNITS

SAMPLES = 600          # steady states (the paper trains on 2,160)
Q = 150                # support vectors (the paper: 300)


def make_samples(path: Path, n: int = SAMPLES, seed: int = 0) -> None:
    """Level flight at the paper's weight: H 0-1000 m, Vx 0-50 m/s, D_com, D_gas -0.03..0,
    D_pow 0..0.03; each state's paper channels and health, one row each."""
    rng = np.random.default_rng(seed)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([*(f"{c}_{UNITS[c]}" for c in PAPER_INPUTS), *ESTIMATED])
        guess, done = None, 0
        while done < n:
            H, V = rng.uniform(0, 1000), rng.uniform(0, 50)
            d = {"D_com": rng.uniform(-0.03, 0), "D_gas": rng.uniform(-0.03, 0), "D_pow": rng.uniform(0, 0.03)}
            eng = TurboshaftEngine(Health(**d))
            try:
                s = eng.trim(FlightCondition(H, V), power=required_power(H, V).per_engine, guess=guess)
            except TurboshaftError:
                continue
            guess = eng.solver.last_x
            w.writerow([getattr(s, c) for c in PAPER_INPUTS] + [d[k] for k in ESTIMATED])
            done += 1
            if done % 100 == 0:
                print(f"  {done}/{n} steady states", flush=True)


def main(out_dir: str = "out/examples") -> int:
    from turboshaft.control.scenario import get
    from turboshaft.studies.cases import run_case

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    data = out / "my_samples.csv"
    make_samples(data)
    table = np.loadtxt(data, delimiter=",", skiprows=1)
    X, Y = table[:, :len(PAPER_INPUTS)], table[:, len(PAPER_INPUTS):]
    model = MRRLSSVR(Q=Q, epsilon=0.0, gamma=2.0**18, v=1.2).fit(X, Y, input_names=list(PAPER_INPUTS),
                                                                  output_names=list(ESTIMATED))
    model.save(out / "my_estimator.npz")
    again = load_model(out / "my_estimator.npz")
    print(f"fitted on {len(X)} samples, {Q} support vectors; saved and loaded back: "
          f"predictions equal {np.array_equal(again.predict(X[:5]), model.predict(X[:5]))}")
    r = run_case(get("fig7"), "mrr-level", again)
    for n in ESTIMATED:
        print(f"  fig7 {n}: true {r['D_true'][n]:+.4f}, estimated {r['D_est'][n]:+.4f}")
    print(f"  E1 {r['E1_max_pct']:.2f} % (the paper's: relative to the true value)")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
