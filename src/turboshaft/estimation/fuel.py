"""The onboard model's fuel flow, matched to the measured gas path: its SMC and HPP through manoeuvres.

The onboard model is solved at the measured spool speeds with both spools in balance. In a
manoeuvre the engine is not there — the governor's fuel runs ahead of the gas generator — but
the host's gas path is quasi-steady (TM-100991's real-time frame, pdf p. 26), so at the measured
speeds the engine *is* the model with another fuel flow. One unknown, the fuel's offset from the
steady fuel at these speeds, from the gas-path residuals by weighted least squares,

    d = (s' W r) / (s' W s),   r = ln y_measured - ln y_model,   s = d ln y / d ln Wf at fixed speeds,

W the inverse variances of the sensors' relative noise (:func:`turboshaft.signals.noise_sd`),
s from one gas-path pass along the fuel (:meth:`turboshaft.engine.engine.TurboshaftEngine.along_fuel`);
SMC and HPP are moved by their own sensitivities times d. While the day read from T2 is still
uncertain (above :data:`DAY_SD_MIN`), the day's error is a second unknown with that
uncertainty as its prior. The health estimate is not moved by the match.

Why, and what it bought on the flight suite (HPP's worst frame 13.8 -> 1.3 % in a descent):
``docs/design/fuel-match.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from turboshaft.signals import RESIDUAL_CHANNELS, noise_sd

#: how the adaptive model's onboard engine is solved at the measured speeds: "steady" (both spools
#: in balance: the paper's onboard model) or "gas-path" (its fuel matched to the measured gas path
#: each frame, as this module does)
ONBOARD = ("steady", "gas-path")
#: the fuel step [1, fraction of the fuel flow] of the sensitivity pass
FUEL_STEP = 0.01
#: a fuel offset [1, ln Wf] beyond which the match is done again from a fresh, corrected step along
#: the fuel (:meth:`~turboshaft.engine.engine.TurboshaftEngine.along_fuel`): below it the
#: sensitivity may be a few frames old (:data:`REUSE`) and from the trim's chord alone, a few per
#: cent off — nothing at the 0.6 % of sensor noise in steady flight, 1 % of HPP at a 20 % fuel step
REFINE = 0.02
#: for how many frames the fuel sensitivity is used again while the offset stays below
#: :data:`REFINE` (it moves with the operating point, slowly: a pass saved in seven frames of eight;
#: the flight suite's HPP and SMC figures the same as with a fresh one every frame)
REUSE = 8
#: the largest fuel offset [1, ln Wf] believed from one frame: beyond it the residuals say something
#: else (a sensor fault, health far off) and the offset is clipped there and reported
MAX_OFFSET = 0.5

#: the day's prior standard deviation [K] above which a match also moves the model's day (the first
#: seconds after the day's reading started or restarted: 1 K / sqrt(frames)); below it the day's
#: own reading is left alone (0.1 K is 0.14 % of HPP at fixed speeds)
DAY_SD_MIN = 0.1
#: the least uncertainty [K] the onboard model's outputs give the day they are solved on, however
#: many frames of T2 its mean has read: that mean is the day's level since it last moved, and a day
#: that moves is found some seconds late — valley_descent's air, warming 0.1 K/s from the
#: descent's start, was 0.76 K ahead of it after 7.5 s; inversion_descent's isothermal layer
#: (0.023 K/s) 0.41 K after 16 s. With this floor every frame's match takes the day's error as a
#: second unknown, read from the gas path (p3 and T3 move 0.8 % per kelvin at fixed speeds) and
#: not from T2: the outputs follow the air the engine is in, while the health estimate and the
#: model's own day are not moved. Chosen on the flights (valley_descent's HPP worst frame 2.75 ->
#: 1.05 %; a larger floor buys the descents nothing more and costs SMC's noise in steady flight:
#: docs/design/fuel-match.md, "The day that moves")
DAY_SD_FLOOR = 0.15


@dataclass(frozen=True)
class Sensitivity:
    """What one unknown u does to the onboard model at fixed speeds: ``gas`` d ln y / du of the
    gas path (RESIDUAL_CHANNELS order), ``hpp`` d HPP / du relative to HPP, ``smc`` d SMC / du (a
    margin: not relative)."""

    gas: tuple[float, ...]
    hpp: float
    smc: float


def sensitivity(model, moved, du: float) -> Sensitivity:
    """The :class:`Sensitivity` from the model's state ``model`` and the same model with the
    unknown moved by ``du`` (``moved``: any record with RESIDUAL_CHANNELS, ``power`` and ``SMC``)."""
    y0 = [getattr(model, c) for c in RESIDUAL_CHANNELS]
    y1 = [getattr(moved, c) for c in RESIDUAL_CHANNELS]
    if not all(v > 0.0 for v in (*y0, *y1, model.power, moved.power)) or not du:   # NaN fails too
        raise ValueError(f"a sensitivity needs positive gas-path readings and powers and a step, got {y0}, {y1}, {du}")
    return Sensitivity(tuple(math.log(b / a) / du for a, b in zip(y0, y1)), (moved.power / model.power - 1.0) / du,
                       (moved.SMC - model.SMC) / du)


def fuel_sensitivity(model, along) -> Sensitivity:
    """The fuel's :class:`Sensitivity` per unit of ln Wf, from ``along`` the model at (1 +
    :data:`FUEL_STEP`) times its fuel (:meth:`~turboshaft.engine.engine.TurboshaftEngine.along_fuel`)."""
    return sensitivity(model, along, math.log1p(FUEL_STEP))


@dataclass
class FuelMatch:
    """One frame's fuel matched to the gas path: ``offset`` [1, ln of the fuel ratio], the
    day's correction ``day_offset`` [K] (0 unless the day was matched too), the matched ``SMC``
    [1] and ``HPP`` [W], and ``clipped`` when the offset hit :data:`MAX_OFFSET`."""

    offset: float
    SMC: float
    HPP: float
    clipped: bool = False
    day_offset: float = 0.0


def match_fuel(y_measured, model, fuel: Sensitivity, day: Sensitivity | None = None,
               day_sd: float = 0.0, left_out=()) -> FuelMatch:
    """The fuel offset that best explains the measured gas path ``y_measured`` (RESIDUAL_CHANNELS
    order: Pa, K) against the onboard model's state ``model`` at the measured speeds, given the
    fuel's :class:`Sensitivity` there (:func:`fuel_sensitivity`); SMC and HPP moved with it.

    ``day``: the sensitivity to the day [per K] (:func:`sensitivity` of the model trimmed on a
    day 1 K warmer), and ``day_sd`` [K] the uncertainty of the model's day: the day's error is
    then a second unknown with that prior, and SMC and HPP move with it too. ``left_out``: channels
    not read (a failed sensor the validation replaced by the model's own value: read, it would pull
    the match to the model's fuel)."""
    y = [float(v) for v in y_measured]
    y0 = [getattr(model, c) for c in RESIDUAL_CHANNELS]
    if len(y) != len(y0) or not all(v > 0.0 for v in (*y, *y0)):   # NaN fails too
        raise ValueError(f"the gas path must be {len(RESIDUAL_CHANNELS)} positive readings ({', '.join(RESIDUAL_CHANNELS)}), got {y}")
    use_day = day is not None and day_sd > 0.0
    st_gas = day.gas if use_day else fuel.gas
    # four numbers: plain floats (numpy's call overhead was 50 us of a 60 us frame); the normal
    # equations of at most two unknowns, the day's prior precision on its diagonal
    aff = aft = att = bf = bt = 0.0
    for c, v, v0, sf, st in zip(RESIDUAL_CHANNELS, y, y0, fuel.gas, st_gas):
        if c in left_out:
            continue
        w = (v / noise_sd(c, v)) ** 2          # of a log residual: the relative noise
        r = math.log(v / v0)
        aff += w * sf * sf
        bf += w * sf * r
        aft += w * sf * st
        att += w * st * st
        bt += w * st * r
    dT = 0.0
    if use_day:
        att += day_sd ** -2
        det = aff * att - aft * aft
        d, dT = ((att * bf - aft * bt) / det, (aff * bt - aft * bf) / det) if det > 0.0 else (0.0, 0.0)
    else:
        d = bf / aff if aff > 0.0 else 0.0
    clipped = abs(d) > MAX_OFFSET
    if clipped:                                # the day's share is not believed either
        d, dT = max(-MAX_OFFSET, min(MAX_OFFSET, d)), 0.0
    rel, smc = fuel.hpp * d, model.SMC + fuel.smc * d
    if use_day:
        rel += day.hpp * dT
        smc += day.smc * dT
    return FuelMatch(d, smc, model.power * (1.0 + rel), clipped, dT)
