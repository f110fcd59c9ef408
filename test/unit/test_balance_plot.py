"""The balance picture (make demo's balance.png) draws the support foot's plate where it is -- it may lie
off the sole frame (sole.centre_x/y) -- and the kick's paths over it."""
import os
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from dynamic_kick import balance_plot
from dynamic_kick.foot_plate import FootPlate
from dynamic_kick.robot_config import load_robot_yaml


def test_a_plate_off_its_sole_frame_is_drawn_where_it_is():
    # 0.18 x 0.1 m, 20 mm ahead of its sole frame and 10 mm outward (the left foot: +y)
    left = FootPlate(x=0.02, y=0.01, half_length=0.09, half_width=0.05, height=0.01)
    (x0, y0), w, h = balance_plot.top_view_rectangle(left)
    assert (w, h) == pytest.approx((100.0, 180.0))
    # drawn to the right is -y: the plate spans y -0.04..0.06 m (drawn -60..40 mm), x -0.07..0.11 m
    assert (x0, x0 + w) == pytest.approx((-60.0, 40.0))
    assert (y0, y0 + h) == pytest.approx((-70.0, 110.0))
    right = FootPlate(x=0.02, y=-0.01, half_length=0.09, half_width=0.05, height=0.01)
    assert balance_plot.top_view_rectangle(right)[0][0] == pytest.approx(-40.0)


def test_a_kick_is_drawn_over_its_support_foot(tmp_path):
    robot = replace(load_robot_yaml(), sole_centre_x=0.02)
    commands = [SimpleNamespace(t=0.01 * i, phase=phase, support="left", com=np.array([0.001 * i, 0.0, 0.3]),
                                cop=(0.001 * i, 0.0), stabilizer_target=np.array([0.001 * i, 0.0]))
                for i, phase in enumerate(["trunk_to_support"] * 5 + ["raise_foot"] * 5)]
    s = balance_plot.samples(commands)
    assert [p[0] for p in s["phases"]] == ["trunk_to_support", "raise_foot"]
    path = balance_plot.plot([("a kick", s)], robot, str(tmp_path / "balance.png"))
    assert os.path.getsize(path) > 10000
