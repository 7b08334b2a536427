"""ClockMap, the run's map from wall time to simulated time: every StepTick lies within the
tolerance of np.interp over its rows, however the stepping rate changes and wherever the
plant holds a step; a steady stretch costs two rows."""
import numpy as np
import pytest

from pixelrig_campaign.clock_map import ClockMap

STEP_S = 0.1
MS = 1_000_000


def interpolated(m, wall_ns):
    rows = np.array(m.rows(), dtype=float)
    return np.interp(np.asarray(wall_ns, dtype=float), rows[:, 0], rows[:, 1])


def worst_error(m, ticks):
    wall, sim = np.array(ticks, dtype=float).T
    return float(np.max(np.abs(interpolated(m, wall) - sim)))


def fed(ticks, tolerance_s=0.05):
    m = ClockMap(tolerance_s)
    for w, s in ticks:
        m.add(w, s)
    return m


def test_a_steady_run_is_two_rows_and_exact():
    ticks = [(10 * MS * k, STEP_S * k) for k in range(1000)]     # 10x real time, no jitter
    m = fed(ticks)
    assert m.rows() == [ticks[0], ticks[-1]]
    assert worst_error(m, ticks) < 1e-9


def test_a_held_step_keeps_the_tick_before_it_and_places_the_flight_before_it_right():
    # As cubedealps_rig_faults at its fsw restart: 30x real time, then the plant holds step
    # 615 for 3 s of wall time (its tick sent again every second), then 10x again.
    ticks, w = [], 0
    for k in range(553, 616):
        ticks.append((w, STEP_S * k))
        w += 3_333_333
    held = ticks[-1]
    for _ in range(3):
        w += 1000 * MS
        ticks.append((w, held[1]))
    for k in range(616, 700):
        w += 10 * MS
        ticks.append((w, STEP_S * k))
    m = fed(ticks)
    assert held in m.rows()
    assert worst_error(m, ticks) <= 0.05 + 1e-9
    # What a map sampled every 0.2 s of wall time got wrong: a report sent 0.1 s of wall time
    # before the hold (3 s of flight) was placed seconds early.
    report_ns = held[0] - 100 * MS
    assert interpolated(m, report_ns) == pytest.approx(held[1] - 3.0, abs=0.06)
    # Wall time inside the hold is the held step's time.
    assert interpolated(m, held[0] + 1500 * MS) == pytest.approx(held[1], abs=0.06)


@pytest.mark.parametrize("seed", range(20))
def test_every_tick_is_within_the_tolerance_of_the_map(seed):
    # Rates from 2x to 40x real time, changing every few steps, jitter of several steps'
    # worth of wall time, and holds of up to 3 s: the bound holds for every tick.
    rng = np.random.default_rng(seed)
    ticks, w, k = [], 0, 0
    while len(ticks) < 3000:
        speed = rng.uniform(2.0, 40.0)
        for _ in range(int(rng.integers(1, 60))):
            w += int(STEP_S / speed * 1e9 * rng.uniform(0.2, 3.0))
            ticks.append((w, STEP_S * k))
            k += 1
        if rng.random() < 0.05:
            for _ in range(int(rng.integers(1, 4))):
                w += int(rng.uniform(0.2, 1.0) * 1e9)
                ticks.append((w, ticks[-1][1]))
    for tolerance in (0.05, 0.5):
        m = fed(ticks, tolerance)
        error = worst_error(m, ticks)
        assert error <= tolerance + 1e-9
        assert len(m.rows()) < len(ticks)
    # The jitter is large enough that a map with few rows would be wrong: the bound binds.
    sparse = fed(ticks[::40] + [ticks[-1]], 0.05)
    assert worst_error(sparse, ticks) > 0.05


def test_the_map_ends_at_the_newest_tick():
    ticks = [(0, 0.0), (10 * MS, 0.1), (20 * MS, 0.2), (25 * MS, 0.3)]
    m = fed(ticks)
    assert m.rows()[-1] == ticks[-1]
    assert m.last == ticks[-1]


def test_a_tick_at_the_same_wall_time_is_not_a_new_point():
    m = fed([(0, 0.0), (10 * MS, 0.1), (10 * MS, 0.2)])
    assert m.rows() == [(0, 0.0), (10 * MS, 0.1)]


def test_an_empty_map_has_no_rows_and_a_bad_tolerance_is_refused():
    assert ClockMap().rows() == []
    assert ClockMap().last is None
    for bad in (0, -0.1, float("nan")):
        with pytest.raises(ValueError, match="tolerance_s must be > 0"):
            ClockMap(bad)
