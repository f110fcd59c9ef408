import glob
import os
import sys

SRC = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "src")
if SRC not in sys.path:
    sys.path.insert(0, SRC)

# dynamic_kick is now the source package; the IK binding (_leg_ik) and the generated messages live in
# the devel space's dynamic_kick folder (on sys.path after `source build/ws/devel/setup.bash`)
import dynamic_kick  # noqa: E402

for _entry in sys.path:
    _devel = os.path.join(_entry, "dynamic_kick")
    if glob.glob(os.path.join(_devel, "_leg_ik*.so")) and _devel not in dynamic_kick.__path__:
        dynamic_kick.__path__.append(_devel)

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def kinematics():
    """The robot's kinematics through the built binding (IK, CoM, the legs' self-collision)."""
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.robot_config import DEFAULT_URDF, load_robot_yaml
    try:
        with open(DEFAULT_URDF) as f:
            return Kinematics(load_robot_yaml(), f.read())
    except ImportError as e:
        pytest.fail("the binding dynamic_kick._leg_ik is not built (make build; source "
                    "build/ws/devel/setup.bash): %s" % e)
