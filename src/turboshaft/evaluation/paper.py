"""The paper's published numbers, in one place.

Li, Huang, Lu & Yang, *An adaptive turbo-shaft engine modeling method based on PS and
MRR-LSSVR algorithms*, Chinese Journal of Aeronautics 26(1), 2013, doi:10.1016/j.cja.2012.12.020
(``shared/reference/paper``). Section 3.3 gives the estimator's settings, section 4 the case
studies (Figs 6-8 in the text, Tables 2 and 3). HPP is printed in kW and converted to W here,
once. Every other module imports these values; none repeats them.

About E2: the tables label it "%", but the tables' own SMC and HPP columns give per mille
(Table 2, point 3: SMC 0.28106 against 0.28130 is 0.085 %, HPP 334.25888 against 334.47487 kW
0.065 %; printed "0.9"). :data:`E2_UNIT_AS_PRINTED` records that, and
:func:`e2_from_table_pct` recomputes the paper's E2 in % from its columns, which is what our
E2 is compared with.
"""

from __future__ import annotations

from dataclasses import dataclass

from turboshaft import signals
from turboshaft.evaluation.metrics import e1_max_pct, e2_max_pct

#: Section 3.3: the MRR-LSSVR settings "fixed ... via the simulation debugging method"
SETTINGS = {"Q": 300, "epsilon": 0.0, "gamma": 2.0**18, "v": 1.2}
#: Section 3.3: training samples
N_TRAIN = 2160
#: Section 3.4: the training envelope: H [m] and Vx [m/s] (its home is the signal contract)
ENVELOPE = signals.ENVELOPE
#: Section 3.3, Fig. 4: every held-out relative error below 5 per mille (of full scale)
FIG4_BOUND = 0.005
#: Section 4: the MRR-LSSVR module's computing time per 50 ms step, "about 1 ms" [s]
COMPUTE_TIME = 1e-3
#: Section 4, conclusions: "the maximum relative errors of estimated engine degenerations are below 2 %"
E1_CLAIM_PCT = 2.0
#: The E2 column of Tables 2 and 3 is in per mille although labelled % (see the module docstring)
E2_UNIT_AS_PRINTED = "per mille (labelled %)"


@dataclass(frozen=True)
class PublishedPoint:
    """One column of Table 2 or 3."""

    point: str                                  # our scenario name
    method: str                                 # "mrr" or "bpnn"
    truth: tuple[float, float, float]           # D_com,r, D_gas,r, D_pow,r [1]
    estimate: tuple[float, float, float]        # D_com, D_gas, D_pow [1]
    e1_pct: float                               # E1,max as printed [%]
    smc_r: float                                # [1]
    smc: float                                  # [1]
    hpp_r: float                                # [W]
    hpp: float                                  # [W]
    e2_printed: float                           # E2,max as printed (per mille, labelled %)

    def e1_recomputed_pct(self) -> float:
        """E1 from the printed estimates with :func:`metrics.e1_max_pct`."""
        return e1_max_pct(self.estimate, self.truth)

    def e2_from_table_pct(self) -> float:
        """E2 in % from the printed SMC and HPP columns."""
        return e2_max_pct(self.smc, self.smc_r, self.hpp, self.hpp_r)


def _p(point, method, truth, est, e1, smc_r, smc, hpp_r_kw, hpp_kw, e2) -> PublishedPoint:
    return PublishedPoint(point, method, truth, est, e1, smc_r, smc, hpp_r_kw * 1e3, hpp_kw * 1e3, e2)


#: Tables 2 and 3, keyed by (scenario name, method)
TABLES: dict[tuple[str, str], PublishedPoint] = {(p.point, p.method): p for p in (
    _p("table2_1", "mrr", (-0.01, -0.03, 0.02), (-0.01013, -0.03014, 0.02025), 1.25, 0.25987, 0.25985, 498.34822, 498.22486, 0.3),
    _p("table2_2", "mrr", (-0.02, -0.01, 0.03), (-0.01996, -0.00994, 0.02981), 0.63, 0.29188, 0.29186, 356.27485, 356.32690, 0.2),
    _p("table2_3", "mrr", (-0.03, -0.02, 0.01), (-0.02997, -0.02034, 0.00987), 1.70, 0.28130, 0.28106, 334.47487, 334.25888, 0.9),
    _p("table2_4", "mrr", (-0.03, -0.03, 0.03), (-0.03004, -0.03023, 0.02984), 0.77, 0.27076, 0.27070, 357.22745, 357.10163, 0.4),
    _p("table3_1", "mrr", (-0.03, -0.03, 0.03), (-0.02966, -0.02997, 0.03041), 1.4, 0.26028, 0.26040, 584.77101, 584.73087, 0.5),
    _p("table3_2", "mrr", (-0.03, -0.03, 0.03), (-0.02986, -0.03007, 0.02979), 0.7, 0.28091, 0.28104, 328.55633, 328.47652, 0.5),
    _p("table3_1", "bpnn", (-0.03, -0.03, 0.03), (-0.02986, -0.03046, 0.03053), 1.7, 0.26028, 0.26007, 584.77101, 584.63942, 0.8),
    _p("table3_2", "bpnn", (-0.03, -0.03, 0.03), (-0.02734, -0.02996, 0.03078), 8.9, 0.28091, 0.28064, 328.55633, 328.67836, 1.0),
)}


@dataclass(frozen=True)
class PublishedFigure:
    """What the text says of Figs 6-8 (section 4)."""

    point: str
    truth: tuple[float, float, float]
    e1_pct: float                    # "maximum relative steady-state error" [%]
    response_s: float | None         # "dynamic response time of system is about ..." [s]
    text: str


FIGURES: dict[str, PublishedFigure] = {f.point: f for f in (
    PublishedFigure("fig6", (-0.03, 0.0, 0.0), 1.2, 9.0,
                    "E1 1.2 %, SMC 0.1 %, HPP 0.02 %, response about 9 s, MRR-LSSVR below 1 ms"),
    PublishedFigure("fig7", (-0.01, -0.02, 0.03), 1.87, 8.0, "E1 1.87 %, response about 8 s, about 1 ms"),
    PublishedFigure("fig8", (-0.02, -0.03, 0.01), 1.35, None, "E1 1.35 %"),
)}

#: The case-study points in the order of the paper
POINTS = ("fig6", "fig7", "fig8", "table2_1", "table2_2", "table2_3", "table2_4", "table3_1", "table3_2")


def published_e1(point: str, method: str = "mrr") -> float | None:
    """The paper's E1,max [%] of ``method`` at ``point``, or None where it publishes none."""
    if (point, method) in TABLES:
        return TABLES[(point, method)].e1_pct
    if method == "mrr" and point in FIGURES:
        return FIGURES[point].e1_pct
    return None


def published_response(point: str) -> float | None:
    """The paper's response time [s] at ``point`` (Figs 6 and 7), or None."""
    f = FIGURES.get(point)
    return f.response_s if f else None
