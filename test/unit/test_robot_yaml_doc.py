"""docs/robot_yaml.md documents every key of the robot YAML: each kick parameter the package has (the
engine's, the stabilizer's, the sensors', engine_rate), each key the robots' YAMLs use, and no key that
does not exist."""
import os
import re

import yaml
from dataclasses import fields

from dynamic_kick.kick_params import KickParams
from dynamic_kick.kick_session import SensorParams
from dynamic_kick.robot_config import PACKAGE_ROOT
from dynamic_kick.stabilizer import StabilizerParams

DOC = os.path.join(PACKAGE_ROOT, "docs", "robot_yaml.md")
ROBOTS = ("kid_humanoid", "small_humanoid", "teen_humanoid", "cad_humanoid")
SECTIONS = ("frames", "legs.left, legs.right", "sole", "standing", "kick")


def doc():
    with open(DOC) as f:
        return f.read()


def documented(text):
    """{section: set of keys}: the backquoted first cells of each section's table rows."""
    out, section = {}, None
    for line in text.splitlines():
        m = re.match(r"^## (.+)$", line)
        if m:
            section = m.group(1).strip()
            continue
        if section in SECTIONS and line.startswith("| `"):
            cell = line.split("|")[1]
            for key in re.findall(r"`([a-z][a-z_]*)`", re.sub(r"\([^)]*\)", "", cell)):
                out.setdefault(section, set()).add(key)
    return out


def kick_keys():
    return {f.name for cls in (KickParams, StabilizerParams, SensorParams) for f in fields(cls)} | {"engine_rate"}


def test_every_kick_parameter_is_documented_and_nothing_else():
    keys = documented(doc())["kick"]
    assert kick_keys() - keys == set(), "not in docs/robot_yaml.md"
    assert keys - kick_keys() == set(), "documented but no such kick parameter"


def test_every_key_the_robots_use_is_documented():
    d = documented(doc())
    for robot in ROBOTS:
        with open(os.path.join(PACKAGE_ROOT, "urdf", robot + ".yaml")) as f:
            data = yaml.safe_load(f)
        assert set(data["frames"]) <= d["frames"], robot
        for side in ("left", "right"):
            assert set(data["legs"][side]) <= d["legs.left, legs.right"], robot
        assert set(data["sole"]) <= d["sole"], robot
        assert set(data["standing"]) <= d["standing"], robot
        assert set(data["kick"]) <= d["kick"], robot
