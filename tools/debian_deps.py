#!/usr/bin/python3
"""Print the Debian packages that package.xml's dependencies need, and check the mapping is complete.

package.xml is the one list of dependencies; this table only says which Debian bookworm package
provides each of them (Debian ships ROS 1 itself, there is no rosdep database here).
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

DEBIAN = {
    "catkin": ["catkin", "python3-catkin-pkg"],
    "message_generation": ["ros-message-generation"],
    "message_runtime": ["ros-message-runtime"],
    "eigen": ["libeigen3-dev"],
    "pybind11-dev": ["pybind11-dev"],
    "python3-dev": ["python3-dev", "python3-venv"],
    "roscpp": ["libroscpp-dev", "ros-core-dev"],
    "rospy": ["python3-rospy"],
    "std_msgs": ["ros-std-msgs"],
    "std_srvs": ["ros-std-srvs", "python3-std-srvs"],
    "geometry_msgs": ["ros-geometry-msgs", "python3-geometry-msgs"],
    "sensor_msgs": ["ros-sensor-msgs", "python3-sensor-msgs"],
    "trajectory_msgs": ["ros-trajectory-msgs", "python3-trajectory-msgs"],
    "visualization_msgs": ["ros-visualization-msgs", "python3-visualization-msgs"],
    "nav_msgs": ["ros-nav-msgs", "python3-nav-msgs"],
    "actionlib": ["libactionlib-dev", "python3-actionlib"],
    "actionlib_msgs": ["ros-actionlib-msgs", "python3-actionlib-msgs"],
    "dynamic_reconfigure": ["python3-dynamic-reconfigure", "libdynamic-reconfigure-config-init-mutex-dev"],
    "orocos_kdl": ["liborocos-kdl-dev"],
    "kdl_parser": ["libkdl-parser-dev"],
    "urdfdom": ["liburdfdom-dev"],
    "fcl": ["libfcl-dev"],
    "urdfdom_tools": ["liburdfdom-tools"],
    "diagnostic_msgs": ["ros-diagnostic-msgs", "python3-diagnostic-msgs"],
    "tf2_ros": ["libtf2-ros-dev", "python3-tf2-ros"],
    "tf2_geometry_msgs": ["python3-tf2-geometry-msgs"],
    "robot_state_publisher": ["ros-robot-state-publisher"],
    "rosbash": ["rosbash"],
    "rviz": ["rviz"],
    "python3-numpy": ["python3-numpy"],
    "python3-yaml": ["python3-yaml"],
    "rostest": ["python3-rostest", "librostest-dev"],
    "gtest": ["libgtest-dev", "googletest"],
    "python3-pytest": ["python3-pytest"],
    "python3-matplotlib": ["python3-matplotlib"],
}
DEP_TAGS = ("depend", "build_depend", "build_export_depend", "exec_depend", "test_depend",
            "buildtool_depend")


def package_xml_deps(path):
    root = ET.parse(path).getroot()
    return sorted({e.text.strip() for tag in DEP_TAGS for e in root.findall(tag)})


def main():
    deps = package_xml_deps(Path(__file__).resolve().parent.parent / "package.xml")
    unknown = [d for d in deps if d not in DEBIAN]
    if unknown:
        sys.exit("package.xml names dependencies with no Debian package in tools/debian_deps.py: %s"
                 % ", ".join(unknown))
    print(" ".join(sorted({p for d in deps for p in DEBIAN[d]})))


if __name__ == "__main__":
    main()
