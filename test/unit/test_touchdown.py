"""lower_foot ends on the flying foot's load (touchdown.py): early, late, never, without pressure."""
import numpy as np
import pytest

from dynamic_kick.kick_params import KickParams
from dynamic_kick.kick_plan import KickGoal, KickPlan
from dynamic_kick.spline import PoseSpline
from dynamic_kick.touchdown import Touchdown

WEIGHT = 70.0          # N
RISE = 0.05            # m: the foot comes down from this in lower_foot (0 .. T1)
T1, T2 = 0.3, 0.6      # lower_foot ends, trunk_back ends
DT = 0.002
P = KickParams()


def plan():
    foot = PoseSpline([(0.0, np.array([0, -0.16, RISE, 0, 0, 0.0])), (T1, np.zeros(6) + [0, -0.16, 0, 0, 0, 0]),
                       (T2, np.array([0, -0.16, 0, 0, 0, 0.0]))])
    trunk = PoseSpline([(0.0, np.array([0, 0, 0.39, 0, 0, 0.0])), (T1, np.array([0, 0, 0.39, 0, 0, 0.0])),
                        (T2, np.array([0, -0.08, 0.39, 0, 0, 0.0]))])
    return KickPlan(goal=KickGoal(0.2, -0.09, 0.0, 1.0), support="left", kicking_foot="right", trunk=trunk,
                    foot=foot, phases=[("lower_foot", 0.0, T1), ("trunk_back", T1, T2)], t_contact=-1.0,
                    ball=np.zeros(2), direction=np.array([1.0, 0.0]), kick_ready_point=np.zeros(2),
                    foot_velocity=1.0)


def run(load_of, fresh=True, until=2.0):
    """Steps at 500 Hz; load_of(commanded foot height) -> N. (commanded heights, phases, touchdown)."""
    p, td = plan(), Touchdown(P, WEIGHT)
    heights, phases, t = [], [], 0.0
    z = RISE
    while t < until and p.phase_at(t) != "done":
        s = td.update(p, t, DT, load_of(z), t, fresh)
        z = p.foot.sample(t)[2] + s.dz
        heights.append(z)
        phases.append("lower_foot" if s.waiting else p.phase_at(t))
        t += DT
    return np.array(heights), phases, td.state, p


def test_ground_met_early_stops_the_foot_there_and_starts_the_trunk_back():
    ground = 0.004                        # the ground 4 mm above where the plan puts it
    z, phases, s, p = run(lambda z: 40.0 if z <= ground else 0.0)
    assert s.touched == "early"
    assert ground - 0.001 <= s.dz <= ground + 0.001          # held where it met the ground
    assert z.min() >= ground - 0.001                         # never pressed into it
    first_back = phases.index("trunk_back")
    assert np.all(np.abs(z[first_back:] - z[first_back]) < 1e-9)


def test_ground_lower_than_planned_the_foot_goes_on_down_until_it_loads():
    ground = -0.006
    z, phases, s, p = run(lambda z: 40.0 if z <= ground else 0.0)
    assert s.touched == "late"
    assert ground - 0.001 <= z.min() <= ground + 0.0005
    waited = phases.count("lower_foot") * DT - T1
    assert waited >= 0.006 / P.touchdown_speed * 0.9        # the clock waited while it went down
    assert p.end_time > T2 + 0.1


def test_no_load_at_all_waits_a_bounded_time_then_the_plan_goes_on():
    z, phases, s, p = run(lambda z: 0.0)
    assert s.touched == "no load"
    assert z.min() == pytest.approx(-P.touchdown_depth, abs=1e-6)
    bound = P.touchdown_depth / P.touchdown_speed + P.touchdown_wait
    assert p.end_time - T2 <= bound + P.touchdown_depth / P.touchdown_speed   # + the soft approach
    assert phases[-1] == "trunk_back"


def test_stale_pressure_keeps_the_plan_s_timing():
    z, phases, s, p = run(lambda z: 0.0, fresh=False)
    assert s.touched == "no pressure"
    assert p.end_time == pytest.approx(T2)
    assert z.min() >= -1e-9


def test_the_last_millimetres_come_down_slowly():
    z, _phases, _s, _p = run(lambda z: 40.0 if z <= 0.0 else 0.0)
    speed = -np.diff(z) / DT
    low = z[1:] < P.touchdown_depth * 0.9
    assert speed[low].max() <= P.touchdown_speed * 1.1
    assert speed.max() > 3 * P.touchdown_speed            # but not the whole way down


def test_one_loaded_reading_is_noise():
    state = {"n": 0}

    def spike(z):
        state["n"] += 1
        return 40.0 if state["n"] == 20 else 0.0
    _z, _phases, s, _p = run(spike)
    assert s.touched == "no load"


def test_a_reading_counts_once_however_many_steps_it_serves():
    p, td = plan(), Touchdown(P, WEIGHT)
    td.update(p, 0.0, DT, 0.0, 0.0, True)     # the foot in the air, unloaded
    for k in range(10):                       # near the ground: one loaded reading, served ten times
        td.update(p, 0.25 + k * DT, DT, 40.0, 0.25, True)
    assert td.state.touched is None
    td.update(p, 0.25 + 10 * DT, DT, 40.0, 0.27, True)
    assert td.state.touched == "early"


def test_cells_loaded_with_the_foot_high_in_the_air_are_not_believed():
    z, _phases, s, p = run(lambda z: 40.0)          # a stuck sensor
    assert s.touched == "loaded in the air"
    assert p.end_time == pytest.approx(T2)
    assert z[-1] == pytest.approx(0.0, abs=1e-9)
