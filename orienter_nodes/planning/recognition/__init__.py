"""Part recognition with the jaw-width sensor (Rao 1993, Ch. 2, SHAPE): ROS-free core.

``plan_recognition`` builds a decision tree of grasps that identifies a part from a known set and
its orientation; ``online`` walks it with measured widths.  Modules: ``sensor``
(sigma = d o Gamma), ``stable_graph`` (graph of stable diameters, R(e)), ``suboptimal`` /
``optimal`` (planners), ``twins`` (pseudo-twins, R2, Theorem 4), ``tree`` (the executable
plan), ``validate`` (request checks), ``budget`` (the deadline and cancel hook a plan is
bounded by), ``residual`` (do the readings fit the identified part, or is it not in the
catalogue?).
"""

from orienter_nodes.planning.recognition.budget import (
    BudgetExceeded, PlanningBudget, PlanningCancelled)
from orienter_nodes.planning.recognition.online import (
    AnalyticGripper, confirm_reading, Identification, OnlineRecognizer, UnexpectedWidth, identify,
    run_plan)
from orienter_nodes.planning.recognition.plan import (
    RecognitionPlan, plan_from_sensors, plan_recognition)
from orienter_nodes.planning.recognition.residual import (
    CatalogueFit, NotInCatalogue, catalogue_fit, check_in_catalogue)
from orienter_nodes.planning.recognition.sensor import (
    SensorFunction, from_rao_angle, to_rao_angle)
from orienter_nodes.planning.recognition.tree import Candidate, RecognitionTree, TreeNode

__all__ = [
    'AnalyticGripper', 'BudgetExceeded', 'Candidate', 'CatalogueFit', 'Identification',
    'NotInCatalogue', 'OnlineRecognizer', 'PlanningBudget', 'PlanningCancelled',
    'RecognitionPlan', 'RecognitionTree', 'SensorFunction', 'TreeNode', 'UnexpectedWidth',
    'catalogue_fit', 'check_in_catalogue', 'confirm_reading', 'from_rao_angle', 'identify',
    'plan_from_sensors', 'plan_recognition', 'run_plan', 'to_rao_angle',
]
