"""Simulated instrumented gripper (ROS-free): pymunk physics decides what a squeeze does."""

from orienter_nodes.sim.config import GripperConfig
from orienter_nodes.sim.gripper import (GripperSim, PlanExecution, ReleaseResult, RestEvent,
                                        SimEvent, SimRun, SimState, SqueezeResult,
                                        TwoAxisResult, check_plan)
from orienter_nodes.sim.jaws import Drive, JawPair
from orienter_nodes.sim.live import LiveGripper, SHUTTING_DOWN, Stopped
from orienter_nodes.sim.pacing import RealTimePacer
from orienter_nodes.sim.part import PartPose

__all__ = ['Drive', 'GripperConfig', 'GripperSim', 'JawPair', 'LiveGripper', 'PartPose',
           'PlanExecution', 'RealTimePacer', 'ReleaseResult', 'RestEvent', 'SimEvent', 'SimRun',
           'SHUTTING_DOWN', 'SimState', 'SqueezeResult', 'Stopped', 'TwoAxisResult', 'check_plan']
