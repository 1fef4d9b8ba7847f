"""``turboshaft bench plant``: every case timed over its rounds, the best round its figure, the
engine's share of a frame a fraction, and the table naming the target."""

import pytest

from turboshaft.bench import plant


def test_every_case_is_timed_its_best_round_reported_and_the_engine_share_a_fraction():
    r = plant.run(log=lambda *a: None, rounds=2)
    assert set(r) == {f"{n}_{m}" for n, m in plant.CASES}
    for k, v in r.items():
        assert v["frames"] == round(v["simulated_s"] / 0.05) > 100, k            # 50 ms frames, the whole flight
        assert len(v["real_time_factor_rounds"]) == 2
        assert v["real_time_factor"] == pytest.approx(max(v["real_time_factor_rounds"]), rel=1e-12)
        assert v["real_time_factor"] == pytest.approx(v["simulated_s"] / v["wall_s"], rel=1e-12)
        assert v["frame_ms"] == pytest.approx(1e3 * v["wall_s"] / v["frames"], rel=1e-12)
        assert 0.0 < v["engine_share"] < 1.0, k
    table = plant.format_table(r)
    assert "best of 2 rounds" in table and table.count("real-time factor") == len(plant.CASES)
    with pytest.raises(ValueError, match="rounds"):
        plant.run(log=lambda *a: None, rounds=0)
