"""dynamic_kick: a reactive kicking engine for humanoid robots (plain Python, no ROS imports here)."""
