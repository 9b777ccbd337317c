"""`gaitlab robot init`: a robot.yaml (version 2) proposed from a robot's own URDF."""

from gaitlab.robot_init.command import robot_init
from gaitlab.robot_init.inspect import Inspection, inspect_urdf
from gaitlab.robot_init.legs import LegChain, find_legs

__all__ = ["Inspection", "LegChain", "find_legs", "inspect_urdf", "robot_init"]
