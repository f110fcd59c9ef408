"""The kick node's parameters: every engine, stabilizer and sensor parameter is tunable through
dynamic_reconfigure (cfg/DynamicKick.cfg), and the robots' YAMLs pass the node's start-up check."""
import glob
import os
from dataclasses import fields
import importlib.util
from importlib.machinery import SourceFileLoader

import pytest

from dynamic_kick.kick_params import KickParams
from dynamic_kick.kick_session import SensorParams
from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_yaml
from dynamic_kick.stabilizer import StabilizerParams

DynamicKickConfig = pytest.importorskip("dynamic_kick.cfg.DynamicKickConfig")
_loader = SourceFileLoader("kick_node", os.path.join(PACKAGE_ROOT, "scripts", "kick_node"))
kick_node = importlib.util.module_from_spec(importlib.util.spec_from_loader("kick_node", _loader))
_loader.exec_module(kick_node)      # the node's module; its main() does not run

# parameters of the node itself, not of a parameter class
NODE_ONLY = {"engine_rate"}


def cfg_names(name):
    return ["kickable_x_min", "kickable_x_max"] if name == "kickable_x" else [name]


def test_every_parameter_class_field_is_in_the_cfg():
    cfg = set(DynamicKickConfig.min)
    missing = [n for cls in (KickParams, StabilizerParams, SensorParams) for f in fields(cls)
               for n in cfg_names(f.name) if n not in cfg]
    assert not missing, "not in cfg/DynamicKick.cfg: %s" % missing
    known = {n for cls in (KickParams, StabilizerParams, SensorParams) for f in fields(cls) for n in cfg_names(f.name)}
    assert cfg - known <= NODE_ONLY, "in the cfg but in no parameter class: %s" % (cfg - known - NODE_ONLY)


def test_reconfigure_values_reach_the_parameter_classes():
    values = kick_node.cfg_values(dict(DynamicKickConfig.defaults, kickable_x_min=-0.02, kickable_x_max=0.33,
                                       joint_timeout=0.07, max_com_offset=0.05))
    assert KickParams.from_dict(values).kickable_x == (-0.02, 0.33)
    assert SensorParams.from_dict(values).joint_timeout == 0.07
    assert StabilizerParams.from_dict(values).max_com_offset == 0.05


ROBOT_YAMLS = sorted(p for p in glob.glob(os.path.join(PACKAGE_ROOT, "urdf", "*.yaml"))
                     if not p.endswith("_kick_animation.yaml"))     # the animations are not robots


@pytest.mark.parametrize("path", ROBOT_YAMLS)
def test_the_robot_yamls_pass_the_nodes_start_up_check(path):
    kick_node.check_kick_defaults(load_robot_yaml(path).kick_defaults)


@pytest.mark.parametrize("bad, words", [({"foot_sped": 0.5}, "no such kick parameter"),
                                        ({"foot_speed": "fast"}, "not a number"),
                                        ({"foot_speed": 50.0}, "outside the range"),
                                        ({"kickable_x": [0.1]}, "pair")])
def test_a_bad_yaml_value_is_named(bad, words):
    with pytest.raises(ValueError, match=words):
        kick_node.check_kick_defaults(bad)
