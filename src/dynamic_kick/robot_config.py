"""The robot's description: its YAML (frames, leg joints, standing pose, kick defaults) and URDF path.

Everything robot-specific comes from here, so another 6-DoF-legged humanoid only needs its own URDF and
YAML.
"""
import os
from dataclasses import dataclass, field
from typing import Dict, List

import yaml

from .foot_plate import FootPlate

GRAVITY = 9.81   # m/s^2

PACKAGE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
DEFAULT_URDF = os.path.join(PACKAGE_ROOT, "urdf", "kid_humanoid.urdf")
DEFAULT_YAML = os.path.join(PACKAGE_ROOT, "urdf", "kid_humanoid.yaml")
# the benchmark's baseline, recorded by scripts/record_animation_kick (not part of the robot's description)
DEFAULT_ANIMATION = os.path.join(PACKAGE_ROOT, "urdf", "kid_humanoid_kick_animation.yaml")

SIDES = ("left", "right")


def other_side(side: str) -> str:
    return "right" if side == "left" else "left"


@dataclass
class Leg:
    side: str
    sole: str
    toe: str
    joints: List[str]
    cleats: List[str]


@dataclass
class RobotConfig:
    base_link: str
    base_footprint: str
    imu_frame: str
    legs: Dict[str, Leg]
    sole_length: float
    sole_width: float
    sole_height: float      # top of the foot plate above the sole plane
    cleat_x: float
    cleat_y: float
    trunk_height: float
    foot_distance: float
    standing_joints: Dict[str, float]
    kick_defaults: Dict[str, object] = field(default_factory=dict)
    torso: str = ""         # the trunk's heaviest link (the simulation pushes it); "" = the URDF's heaviest
    sole_centre_x: float = 0.0   # the foot plate's centre in the sole frame: ahead ...
    sole_centre_y: float = 0.0   # ... and outward (+y of the left sole, -y of the right); foot_plate.py

    @property
    def leg_joints(self) -> List[str]:
        return self.legs["left"].joints + self.legs["right"].joints

    def side_of_sole(self, frame: str) -> str:
        for side, leg in self.legs.items():
            if leg.sole == frame:
                return side
        raise ValueError("%r is not a sole frame of this robot (%s, %s)"
                         % (frame, self.legs["left"].sole, self.legs["right"].sole))

    def plate(self, side: str):
        """That foot's plate (its collision box) in its sole frame: a foot_plate.FootPlate."""
        return FootPlate.of(self, side)

    def cleat_positions(self, side: str):
        """That foot's cleat (x, y) in its sole frame, in FootPressure order: FL, FR, BL, BR (at
        (+-cleat_x, +-cleat_y) from the plate's centre)."""
        return self.plate(side).inset(self.cleat_x, self.cleat_y)


def load_robot_config(data) -> RobotConfig:
    """Build a RobotConfig from a parsed YAML dict (a file's content or a ROS parameter tree)."""
    try:
        legs = {side: Leg(side=side, sole=d["sole"], toe=d.get("toe", ""), joints=list(d["joints"]),
                          cleats=list(d.get("cleats", [])))
                for side, d in ((s, data["legs"][s]) for s in SIDES)}
        for leg in legs.values():
            if len(leg.joints) != 6:
                raise ValueError("leg %s must list 6 joints (hip yaw, roll, pitch, knee, ankle pitch, "
                                 "roll), got %d" % (leg.side, len(leg.joints)))
        return RobotConfig(
            base_link=data["frames"]["base_link"],
            base_footprint=data["frames"].get("base_footprint", "base_footprint"),
            imu_frame=data["frames"].get("imu", ""),
            legs=legs,
            sole_length=float(data["sole"]["length"]),
            sole_width=float(data["sole"]["width"]),
            sole_height=float(data["sole"].get("height", 0.02)),
            cleat_x=float(data["sole"]["cleat_x"]),
            cleat_y=float(data["sole"]["cleat_y"]),
            trunk_height=float(data["standing"]["trunk_height"]),
            foot_distance=float(data["standing"]["foot_distance"]),
            standing_joints={k: float(v) for k, v in data["standing"].get("joints", {}).items()},
            kick_defaults=dict(data.get("kick", {})),
            torso=data["frames"].get("torso", ""),
            sole_centre_x=float(data["sole"].get("centre_x", 0.0)),
            sole_centre_y=float(data["sole"].get("centre_y", 0.0)),
        )
    except KeyError as e:
        raise ValueError("robot YAML is missing the key %s" % e) from None


def load_robot_yaml(path: str = DEFAULT_YAML) -> RobotConfig:
    with open(path) as f:
        return load_robot_config(yaml.safe_load(f))
