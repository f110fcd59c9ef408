"""The family gate (kick_families.FAMILY_GATE, FootSearch.families_possible, feet_search.gated): a pass after
the first none of whose families (face, contact point, tilt) has its shared poses pass — on the pass's
stretch or on the shorter one — is not searched. It must be exact: such a pass, searched anyway, finds
no kick and no fallback and puts no kick through stage 2; and the planner answers every goal as it does
without the gate (the same plan, sample by sample; an UNREACHABLE answer naming both feet and, for each,
the first pass's closest miss as before), searching fewer passes. Goals placed from the robot's feet and
stance (goal_places): a ball far ahead, one beside the foot kicked 45 deg across, one ahead of the other
foot kicked 60 deg outward, one beyond the outer edge kicked 45 deg away."""
import re

import numpy as np
import pytest

from dynamic_kick import kick_families
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.geometry import inverse
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kick_params import KickParams
from dynamic_kick.robot_config import load_robot_yaml
from dynamic_kick.search import LATE_PASSES, PASSES, FootSearch

ROBOT = load_robot_yaml()
PARAMS = KickParams.from_dict(ROBOT.kick_defaults)
PLACES = GoalPlaces.of(ROBOT, PARAMS)
GOALS = [(2.375, -0.625, 0.0, 2 / 3), (1.0, -1.875, 45.0, 2 / 3), (1.25, 1.0, -60.0, 1.0),
         (2.0, 1.875, 45.0, 2 / 3)]


def standing():
    return Sensors(t=0.0, joints=dict(ROBOT.standing_joints))


@pytest.mark.parametrize("place", GOALS)
def test_a_pass_the_gate_skips_finds_no_kick_when_searched(kinematics, monkeypatch, place):
    goal = KickGoal(*PLACES.goal(*place))
    c = KickController(ROBOT, kinematics, PARAMS)
    joints = dict(ROBOT.standing_joints)
    left, right = kinematics.soles_in_base(joints)
    bias = kinematics.com_in_support("left", joints)[:2] - inverse(left)[:2, 3]
    starts = c.engine.starts(goal, left, right, com_bias=bias)
    screened = []
    stage2 = FootSearch.kick_poses

    def counted(self, k, g):
        screened.append(k)
        return stage2(self, k, g)
    monkeypatch.setattr(FootSearch, "kick_poses", counted)
    skipped = 0
    for variant in PASSES[1:] + LATE_PASSES:
        for foot, start in starts.items():
            gate = FootSearch(c.engine, goal, foot, start, "default", variant)
            if gate.families_possible():
                continue
            skipped += 1
            assert gate.best is not None and gate.best[0][0] == 0      # the families' misses are named
            searched = FootSearch(c.engine, goal, foot, start, "default", variant)
            del screened[:]
            plan, reason = searched.run()
            assert plan is None and searched.fallback_plan() is None, (foot, variant)
            assert screened == [], (foot, variant, screened[:3])
            assert reason
    assert skipped > 0 or place == GOALS[-1]


def answer(kinematics, goal, monkeypatch, gate):
    """(the plan or the UNREACHABLE text, the passes searched as [(foot, variant)])."""
    calls = []
    ranked = FootSearch.ranked_kicks

    def counted(self):
        calls.append((self.kicking, tuple(sorted(self.variant.items()))))
        return ranked(self)
    with monkeypatch.context() as m:
        m.setattr(kick_families, "FAMILY_GATE", gate)
        m.setattr(FootSearch, "ranked_kicks", counted)
        try:
            result = KickController(ROBOT, kinematics, PARAMS).plan_kick(goal, standing())
        except GoalUnreachable as e:
            result = str(e)
    return result, calls


@pytest.mark.parametrize("place", GOALS)
def test_the_gate_gives_the_same_answers_searching_fewer_passes(kinematics, monkeypatch, place):
    goal = KickGoal(*PLACES.goal(*place))
    without, every = answer(kinematics, goal, monkeypatch, False)
    with_gate, gated = answer(kinematics, goal, monkeypatch, True)
    assert type(with_gate) is type(without)
    if isinstance(without, str):
        for foot in ("left", "right"):
            assert "%s foot:" % foot in with_gate
        # each foot's first-pass closest miss as before (the later passes' nearest may be another pass's)
        first = [part.split("; nearest with the later passes: ")[0]
                 for part in re.split(r"; (?=(?:left|right) foot: )", without)]
        assert len(first) == 2 and all(part in with_gate for part in first), (without, with_gate)
    else:
        assert with_gate.kicking_foot == without.kicking_foot
        a, b = with_gate.samples(0.01), without.samples(0.01)
        assert len(a) == len(b)
        for x, y in zip(a, b):
            assert np.allclose(x.trunk, y.trunk, atol=1e-9) and np.allclose(x.flying_foot, y.flying_foot, atol=1e-9)
    assert len(gated) <= len(every)
    if place == GOALS[0]:
        assert len(gated) < len(every), (gated, every)      # the far ball: later passes left out
