"""The robot a script runs on: `--urdf` and `--robot-yaml` (default: the package's kid humanoid), and
the files that go with them. ROS-free; every script in scripts/ that simulates or plans takes these."""
import argparse
import os
from dataclasses import dataclass

from .robot_config import DEFAULT_URDF, DEFAULT_YAML, RobotConfig, load_robot_yaml
from .urdf_text import read_urdf


def add_robot_arguments(parser: argparse.ArgumentParser):
    parser.add_argument("--urdf", default=DEFAULT_URDF, help="the robot's URDF (default: %(default)s)")
    parser.add_argument("--robot-yaml", default=DEFAULT_YAML,
                        help="the robot's YAML (frames, legs, sole, standing pose, kick defaults; "
                             "make_robot_yaml writes one; default: %(default)s)")
    return parser


def animation_path(robot_yaml: str) -> str:
    """The robot's animation baseline (record_animation_kick): <robot yaml>_kick_animation.yaml beside it."""
    stem, _ext = os.path.splitext(os.path.abspath(robot_yaml))
    return stem + "_kick_animation.yaml"


@dataclass
class Robot:
    """One robot: its YAML's config and its URDF."""
    config: RobotConfig
    urdf: str          # path
    yaml: str          # path
    urdf_xml: str

    @property
    def animation(self) -> str:
        return animation_path(self.yaml)

    @property
    def mass(self) -> float:
        """kg: the URDF's links summed."""
        import xml.etree.ElementTree as ET
        return sum(float(m.get("value", 0.0)) for m in ET.fromstring(self.urdf_xml).iter("mass"))

    @property
    def worker_args(self):
        """evaluation.run_tasks(worker_args=...): (robot_yaml, urdf, animation)."""
        return (self.yaml, self.urdf, self.animation)


def load_robot(urdf: str = DEFAULT_URDF, robot_yaml: str = DEFAULT_YAML) -> Robot:
    urdf, robot_yaml = os.path.abspath(urdf), os.path.abspath(robot_yaml)
    return Robot(load_robot_yaml(robot_yaml), urdf, robot_yaml, read_urdf(urdf))


def robot_from_args(args) -> Robot:
    return load_robot(args.urdf, args.robot_yaml)
