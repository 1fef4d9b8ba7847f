"""Fit the calibrated coefficients of :class:`RotorcraftParameters` to the two published
target sets (run ``python -m turboshaft.helicopter.calibration`` to redo the fit and print
the table; the fitted values are written into the class defaults by hand, with this module's
output in the commit)."""

from __future__ import annotations

import math

import numpy as np

from turboshaft.helicopter.rotor import TABLE_B1_WEIGHT, UH60A, RotorcraftParameters, required_power

HP = 745.69987158227
KT = 0.514444
FPM = 0.00508

#: NASA TM-100991 Table B.1 (pdf p.67): total engine power of both engines at 16,825 lb, sea
#: level. Equivalent airspeed at sea level equals true airspeed.
TABLE_B1 = [
    ("hover", 0.0, 0.0, 0.0, 2 * 911.1 * HP),
    ("80 kt level", 0.0, 80 * KT, 0.0, 2 * 552.6 * HP),
    ("80 kt, 1000 ft/min descent", 0.0, 80 * KT, -1000 * FPM, 2 * 302.6 * HP),
]
#: The paper's HPP_r (Tables 2 and 3), kW, one engine's share: (H m, Vx m/s, kW)
PAPER_HPP = [(0.0, 0.0, 584.77101), (100.0, 12.0, 498.34822), (300.0, 25.0, 356.27485),
             (550.0, 33.0, 328.55633), (700.0, 44.0, 334.47487), (1000.0, 50.0, 357.22745)]


def table(p: RotorcraftParameters = UH60A) -> list[tuple[str, float, float, float]]:
    """(case, model W, target W, relative error) for both target sets."""
    rows = []
    for name, H, V, Vc, target in TABLE_B1:
        model = required_power(H, V, Vc, weight=TABLE_B1_WEIGHT, p=p).total
        rows.append((f"Table B.1 {name}", model, target, model / target - 1))
    for H, V, kw in PAPER_HPP:
        model = required_power(H, V, 0.0, p=p).per_engine
        rows.append((f"paper HPP_r H={H:.0f} m Vx={V:.0f} m/s", model, kw * 1e3, model / (kw * 1e3) - 1))
    return rows


def fit() -> RotorcraftParameters:
    from scipy.optimize import least_squares

    names = UH60A.calibrated
    x0 = np.array([1.15, 1.0, 0.0085, 2.5, 0.03, 0.97, 70000.0])
    # bounds: the physically plausible ranges of each coefficient (Leishman 2006: kappa 1.1-1.25,
    # Cd0 0.007-0.011; UH-60A-class flat-plate area 2-3 m^2; download 2-6 %; transmission and
    # accessory efficiency 95-99 %); the paper's weight anywhere in 40-90 kN
    lo = np.array([1.05, 0.0, 0.007, 1.5, 0.0, 0.95, 40000.0])
    hi = np.array([1.25, 10.0, 0.011, 3.0, 0.06, 0.99, 90000.0])
    scale = np.array([0.1, 1.0, 0.001, 1.0, 0.01, 0.01, 5000.0])

    def resid(x):
        p = UH60A.with_(**dict(zip(names, x)))
        return [err for *_, err in table(p)]

    # least squares first, then the worst case: minimize the 8-norm of the errors (close to the
    # max error, which the 5 % requirement bounds)
    res = least_squares(resid, x0, bounds=(lo, hi), x_scale=scale)
    res = least_squares(lambda x: np.abs(resid(x)) ** 4 * 1e4, res.x, bounds=(lo, hi), x_scale=scale)
    return UH60A.with_(**dict(zip(names, res.x)))


def main() -> None:
    p = fit()
    for n in p.calibrated:
        print(f"{n} = {getattr(p, n)!r}")
    for case, model, target, err in table(p):
        print(f"{case:<45} model {model / 1e3:9.2f} kW  target {target / 1e3:9.2f} kW  {100 * err:+6.2f} %")
    print(f"paper gross weight {p.paper_gross_weight / 4.4482216152605:.0f} lb; "
          f"max |error| {max(abs(r[3]) for r in table(p)) * 100:.2f} %")
    assert math.isfinite(p.paper_gross_weight)


if __name__ == "__main__":
    main()
