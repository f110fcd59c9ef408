# Used by catkin_python_setup(); not for pip.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["dynamic_kick", "dynamic_kick.robot_yaml", "dynamic_kick.ros"],
                                 package_dir={"": "src"}))
