"""A starting robot YAML for a new humanoid, from its URDF (`rosrun dynamic_kick make_robot_yaml URDF`).

Plain Python (numpy and the IK binding; no ROS). A module a step:
- urdf_tree.py: the URDF's links and joints, forward kinematics of any link;
- facts.py: what the URDF says (RobotFacts): the legs -- the two chains of six movable joints from
  base_link (the URDF's root unless named) to the fixed links under an ankle, or the chains to the sole
  frames named on the command line; left is the one at +y (REP 103) --, each foot's sole frame, toe,
  pressure sensor frames and sole box, the leg length (hip pitch axis to sole, straight leg), the hip
  distance;
- stance.py: the standing pose from the IK (dynamic_kick.kinematics.Kinematics, the C++ library's
  binding): the hips a crouch ratio of the leg length above the soles, the soles at a stance derived from
  the hip distance and the sole's width; the servos' speed at the foot in the kick pose;
- kick_defaults.py: the kick defaults scaled from leg length, sole size, stance, ball radius and servo
  speed;
- writer.py: the YAML's text (values.py: how a value is rounded and spelt).

Every value of the YAML is commented with where it came from. The rules' ratios are rules of thumb
(they give the kid humanoid's hand-tuned YAML back within a few per cent); a new robot's YAML is a start
to tune from, not a tuned one.
"""
from .facts import RobotFacts, robot_facts
from .kick_defaults import known_kick_keys
from .urdf_tree import RobotYamlError, UrdfTree
from .kick_defaults import MAX_TRUNK_LEAN
from .writer import DEFAULT_BALL_RADIUS, make_robot_yaml, make_robot_yaml_file

__all__ = ["DEFAULT_BALL_RADIUS", "MAX_TRUNK_LEAN", "RobotFacts", "RobotYamlError", "UrdfTree", "known_kick_keys",
           "make_robot_yaml", "make_robot_yaml_file", "robot_facts"]
