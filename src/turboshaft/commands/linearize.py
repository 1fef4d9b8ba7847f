"""``turboshaft linearize``: the 2-, 3-, 5- and 6-DOF linear models at the report's trims, against Appendix B."""

from __future__ import annotations

import json
import sys

from turboshaft.commands.common import add_json


def add_parser(sub) -> None:
    from turboshaft.engine.report_tables import TABLE_B1

    p = sub.add_parser("linearize", help="linear models (2, 3, 5, 6 states; input Wf) at the Table B.1 trims vs the report",
                       description="Central differences of the engine's rates at each Table B.1 trim, every "
                       "integration suppressed, beside the report's Figures B1-B12: 2-DOF (NG, NP), 3-DOF (and "
                       "T41: the station-4.1 heat sink), 5-DOF (NG, NP, P3, P41, P45: the volume dynamics) and "
                       "6-DOF (both), element by element and by eigenvalue, in the report's units (rpm, psia, degR, "
                       "lbm/s). The NP row needs the report's test load: its inertia and torque-speed slope are "
                       "identified from the 2-DOF A_NP,NG and A_NP,NP, so the rest of every NP row is a prediction.")
    p.add_argument("--trim", choices=(*TABLE_B1, "all"), default="all")
    p.add_argument("--dof", choices=("2", "3", "5", "6", "all"), default="all", help="which models (default all)")
    p.add_argument("--gas", choices=("report", "real"), default="report",
                   help="gas properties: the report's station fits (default) or real gas")
    p.add_argument("--report-method", action="store_true",
                   help="extract as the report's numbers show it did, from the engine as it runs: straight-segment "
                   "map lookups and 1 %% central differences (default: the engine's smooth variant, PCHIP maps, "
                   "1e-4 differences)")
    p.add_argument("--markdown", metavar="FILE", help="also write the comparison as a Markdown report")
    add_json(p, "the models as JSON")
    p.set_defaults(func=run)


#: an element below this fraction of its row's largest is printed as 0: below what the central
#: differences resolve — their truncation error is about step^2, 1e-8 of the row at the 1e-4 step;
#: their round-off 1e-16 of it (measured: -6.4e-13 beside 4,500 on one BLAS kernel, exactly 0 on
#: another), and an element of 1e-9 of its row moved in its fourth digit under 1e-12 of round-off
RESOLVED = 1e-7


def _row(element: str) -> str:
    """The state an element's row belongs to: A_P41,NG and b_P41 -> P41."""
    return element.split("_", 1)[1].split(",", 1)[0]


def _row_scales(elements: list[dict]) -> dict[str, float]:
    scales: dict[str, float] = {}
    for e in elements:
        scales[_row(e["element"])] = max(scales.get(_row(e["element"]), 0.0), abs(e["turboshaft"]))
    return scales


def _resolved(value: float, row_scale: float) -> float:
    """``value`` as far as its row resolves it (0.0 below :data:`RESOLVED` of the row's largest)."""
    return 0.0 if abs(value) <= RESOLVED * row_scale else value


def markdown(results: list[dict], report_method: bool = False) -> str:
    """The comparison as a Markdown report: a summary table and every element."""
    from turboshaft.engine import linear

    lines = ["# Linear models against NASA TM-100991 Appendix B", "",
             "Written by `turboshaft linearize --markdown`. Report units (rpm, psia, degR, lbm/s). An element is "
             f"judged when it is at least 5 % of its row's largest in the report; the criteria are "
             f"{linear.ELEMENT_TOLERANCE:.0%} per element and {linear.EIGENVALUE_TOLERANCE:.0%} per eigenvalue. The "
             "report's "
             "load (the rotor's inertia, torque-speed slope) is identified from the 2-DOF A_NP,NG and A_NP,NP; those "
             "two are not "
             "judged. Eigenvalues are compared in order of their real parts; where the report's printed matrix "
             "has an unstable or oscillatory mode (its 6-DOF models), its spectrum is shown but not judged.", "",
             ("Extracted **as the report did** (`--report-method`), from the engine as it runs: the maps as "
              "straight-segment lookups, 1 % central differences." if report_method else
              "Extracted from the engine's smooth variant (PCHIP maps, 1e-4 central differences); "
              "[linear_report_method.md](linear_report_method.md) extracts as the report did "
              "(`--report-method`: straight-segment lookups, 1 % differences)."), "",
             "| model | figure | elements within 15 % | worst element | eigenvalues (ours / report) | within 10 % |",
             "|---|---|---|---|---|---|"]
    for r in results:
        worst = next((e for e in r["elements"] if e["element"] == r["worst_element"]), None)
        w = f"{worst['element']} {100 * worst['error']:+.1f} %" if worst else "--"
        ev = ", ".join(f"{a:.3f} / {b:.3f}" for a, b in zip(r["eigenvalues"]["turboshaft"], r["eigenvalues"]["report"]))
        within = (f"{r['eigenvalues_within']}/{r['eigenvalues_judged']}" if r["eigenvalues"]["report_real_and_stable"]
                  else "not judged: the printed matrix is " + ("unstable" if max(r["eigenvalues"]["report"]) > 0
                                                               else "oscillatory"))
        lines.append(f"| {r['dof']}-DOF {r['trim']} | {r['source']} | {r['elements_within']}/{r['elements_judged']} "
                     f"| {w} | {ev} | {within} |")
    for r in results:
        lines += ["", f"## {r['dof']}-DOF, {r['trim']} ({r['source']})", "",
                  "| element | turboshaft | report | error | judged |", "|---|---|---|---|---|"]
        rows = _row_scales(r["elements"])
        for e in r["elements"]:
            err = f"{100 * e['error']:+.1f} %" if e["error"] is not None else "--"
            ours = _resolved(e["turboshaft"], rows[_row(e["element"])])
            lines.append(f"| {e['element']} | {ours:.4g} | {e['report']:.4g} | {err} | "
                         f"{e.get('note', 'yes' if e['significant'] else 'no')} |")
    return "\n".join(lines) + "\n"


def run(args) -> int:
    from turboshaft.engine.linear import EIGENVALUE_TOLERANCE, ELEMENT_TOLERANCE, REPORT_METHOD, judge
    from turboshaft.engine.report_tables import TABLE_B1
    from turboshaft.errors import TurboshaftError

    trims = list(TABLE_B1) if args.trim == "all" else [args.trim]
    dofs = (2, 3, 5, 6) if args.dof == "all" else (int(args.dof),)
    try:
        how = REPORT_METHOD if args.report_method else {}
        out = [judge(t, d, gas=args.gas, **how) for d in dofs for t in trims]
    except (TurboshaftError, ValueError) as exc:
        print(f"turboshaft linearize: {exc}", file=sys.stderr)
        return 2
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(markdown(out, report_method=args.report_method))
    if args.json:
        print(json.dumps(out, indent=1))
        return 0
    for r in out:
        print(f"{r['dof']}-DOF {r['trim']} ({r['source']}); report's load identified: "
              f"J {r['load']['J_load_kg_m2']:.3f} kg m^2, slope {r['load']['slope_N_m_s_per_rad']:.3f} N m s/rad")
        for e in r["elements"]:
            err = f"{100 * e['error']:+7.1f} %" if e["error"] is not None else "      --"
            mark = e.get("note", "" if e["significant"] else "(not judged: < 5 % of its row)")
            print(f"  {e['element']:10s} {e['turboshaft']:12.4g} {e['report']:12.4g} {err}  {mark}")
        ev, er = r["eigenvalues"]["turboshaft"], r["eigenvalues"]["report"]
        print("  eigenvalues " + ", ".join(f"{a:.3f}" for a in ev) + "   report " + ", ".join(f"{a:.3f}" for a in er))
        print(f"  within tolerance: {r['elements_within']}/{r['elements_judged']} elements, "
              f"{r['eigenvalues_within']}/{r['eigenvalues_judged']} eigenvalues")
    total = {k: sum(r[k] for r in out) for k in ("elements_within", "elements_judged", "eigenvalues_within",
                                                 "eigenvalues_judged")}
    print(f"total over {len(out)} model(s): {total['elements_within']}/{total['elements_judged']} elements within "
          f"{ELEMENT_TOLERANCE:.0%}, {total['eigenvalues_within']}/{total['eigenvalues_judged']} eigenvalues within "
          f"{EIGENVALUE_TOLERANCE:.0%} of the report's")
    if args.markdown:
        print(f"wrote {args.markdown}")
    return 0
