"""``turboshaft linearize``: the 2-DOF linear model at the report's trims, against Appendix B."""

from __future__ import annotations

import json
import sys

from turboshaft.commands.common import add_json


def add_parser(sub) -> None:
    from turboshaft.engine.linear import REPORT_FIGURES

    p = sub.add_parser("linearize", help="2-DOF linear models (NG, NP; input Wf) at the Table B.1 trims vs the report",
                       description="Central differences of the spool accelerations at each Table B.1 trim, every "
                       "integration suppressed, beside the report's Figures B1, B3, B5 element by element and by "
                       "eigenvalue (report units: 1/s, rpm/s per lbm/s). The NP row needs the report's test load: "
                       "its inertia and torque-speed slope are identified from A_NP,NG and A_NP,NP, so b_NP is a "
                       "prediction.")
    p.add_argument("--trim", choices=(*REPORT_FIGURES, "all"), default="all")
    add_json(p, "the models as JSON")
    p.set_defaults(func=run)


def compare(trim: str) -> dict:
    from turboshaft.engine.linear import identify_load, linearize, report_model
    from turboshaft.engine.report_tables import report_condition, trim_b1

    eng, st = trim_b1(trim)
    cond = report_condition()
    ref = report_model(trim)
    J_load, slope = identify_load(eng, st, cond, ref)
    ours = linearize(eng, st, cond, J_load=J_load, load_slope=slope)
    (A, b), (Ar, br) = ours.in_report_units(), ref.in_report_units()
    names = ["A_NG,NG", "A_NG,NP", "A_NP,NG", "A_NP,NP", "b_NG", "b_NP"]
    mine = [A[0, 0], A[0, 1], A[1, 0], A[1, 1], b[0], b[1]]
    theirs = [Ar[0, 0], Ar[0, 1], Ar[1, 0], Ar[1, 1], br[0], br[1]]
    rows = {n: {"turboshaft": float(m), "report": float(r),
                "error_pct": (100.0 * (m - r) / abs(r)) if r else None} for n, m, r in zip(names, mine, theirs)}
    rows["A_NP,NG"]["note"] = rows["A_NP,NP"]["note"] = "fitted (the report's load)"
    return {"trim": trim, "source": ref.source, "elements": rows,
            "eigenvalues": {"turboshaft": ours.eigenvalues.tolist(), "report": ref.eigenvalues.tolist()},
            "load": {"J_load_kg_m2": J_load, "slope_N_m_s_per_rad": slope}}


def run(args) -> int:
    from turboshaft.engine.linear import REPORT_FIGURES
    from turboshaft.errors import TurboshaftError

    try:
        out = [compare(t) for t in (REPORT_FIGURES if args.trim == "all" else [args.trim])]
    except (TurboshaftError, ValueError) as exc:
        print(f"turboshaft linearize: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(out, indent=1))
        return 0
    for r in out:
        print(f"{r['trim']} ({r['source']}); report's load identified: J {r['load']['J_load_kg_m2']:.3f} kg m^2, "
              f"slope {r['load']['slope_N_m_s_per_rad']:.3f} N m s/rad")
        for n, e in r["elements"].items():
            err = f"{e['error_pct']:+7.1f} %" if e["error_pct"] is not None else "      --"
            print(f"  {n:8s} {e['turboshaft']:12.4g} {e['report']:12.4g} {err}  {e.get('note', '')}")
        ev, er = r["eigenvalues"]["turboshaft"], r["eigenvalues"]["report"]
        print("  eigenvalues " + ", ".join(f"{a:.3f}" for a in ev) + "   report " + ", ".join(f"{a:.3f}" for a in er))
    return 0
