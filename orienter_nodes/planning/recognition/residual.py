"""Is the part in the catalogue?  Residuals of the measured widths against the plan's prediction.

A recognition tree only tells the catalogue's parts apart (Rao 1993, Sec. 2.2.4): each reading
selects the width range it falls in, so a part outside the catalogue whose widths happen to land
in the ranges ends at a leaf and is "identified" as the part that owns it.  The tree cannot notice;
the readings can.  Each grasp the plan made has a predicted width for the identified part: its
first grasp leaves it in any stable class (the start is arbitrary), and every later grasp rotates
the gripper by the node's ``rotate_by`` and squeezes it to the class the sensor function gives
(sigma = d o Gamma, Rao 1993, Sec. 2.2.1; ``SensorFunction.grasp_class``).  Of all the class
sequences the part can go through, the one whose largest residual |measured - predicted| is least
is its best fit (a bottleneck path, found by dynamic programming over the part's classes); it must
end at the leaf's orientation.  When even that residual exceeds the tolerance, the widths do not
fit the part, and the part is reported as not in the catalogue, with the residual and the grasp
that gave it away.

**Tolerance.**  The plan guarantees the right branch for reading errors below eps / 2 (eps the
plan's sensor tolerance, Sec. 2.2.3), so a catalogue part reads within eps / 2 of its prediction;
``reading_error`` (m) is a floor for plans made with a tolerance finer than the gripper reads.

**Angular accuracy.**  A gripper that turns within ``angular_accuracy`` (rad) of the angle it was
sent to may, from a rotation that close to a step boundary of Gamma, squeeze the part into the
neighbouring class: the outcomes of every rotation within that accuracy are predictions too.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.tolerances import ANGLE_TOL
from orienter_nodes.planning.recognition.online import Identification
from orienter_nodes.planning.recognition.plan import RecognitionPlan
from orienter_nodes.planning.recognition.sensor import HALF_TURN, SensorFunction


class NotInCatalogue(InputError):
    """The measured widths do not fit any part the plan ended at: the part is unknown."""

    def __init__(self, message: str, fit: 'CatalogueFit') -> None:
        super().__init__(message)
        self.fit = fit


@dataclass(frozen=True)
class Residual:
    """One grasp's reading against the width the part would read there."""

    grasp: int
    measured: float
    predicted: float

    @property
    def value(self) -> float:
        """|measured - predicted| (m)."""
        return abs(self.measured - self.predicted)


@dataclass(frozen=True)
class CatalogueFit:
    """The best fit of the readings to one part: its largest residual and the tolerance."""

    part: str
    worst: Residual
    tolerance: float

    @property
    def fits(self) -> bool:
        """True when every reading lies within the tolerance of the part's prediction."""
        return self.worst.value <= self.tolerance

    def describe(self, gripper_angles: Sequence[float] = ()) -> str:
        """The fit for a person, in millimetres; the grasp's gripper angle when given."""
        w = self.worst
        where = f'grasp {w.grasp}'
        if w.grasp < len(gripper_angles):
            where += f' (gripper at {math.degrees(gripper_angles[w.grasp]):.2f} deg)'
        return (f"worst residual {w.value * 1e3:.4f} mm at {where}: read "
                f"{w.measured * 1e3:.4f} mm where '{self.part}' reads {w.predicted * 1e3:.4f} mm "
                f'(tolerance {self.tolerance * 1e3:.4f} mm)')


def residual_tolerance(plan_tolerance: float, reading_error: float = 0.0) -> float:
    """Largest residual (m) of a catalogue part: half the plan's sensor tolerance eps (the
    reading error its branches absorb, Rao 1993, Sec. 2.2.3), at least ``reading_error``."""
    return max(0.5 * float(plan_tolerance), float(reading_error))


def reachable_classes(sensor: SensorFunction, cls: int, delta: float,
                      slack: float = 0.0) -> np.ndarray:
    """Classes a squeeze can leave the part in from class ``cls`` after the gripper rotates by
    any angle within ``slack`` of ``delta``: the pieces of Gamma that the pre-grasp orientations
    [phi - delta - slack, phi - delta + slack] meet (one class when ``slack`` is 0)."""
    if 2.0 * slack >= HALF_TURN:
        return np.unique(sensor.piece_class)
    start = (sensor.class_orientation[cls] - delta - slack) % HALF_TURN
    offset = (sensor.breaks - start) % HALF_TURN
    entered = np.flatnonzero((offset > 0.0) & (offset <= 2.0 * slack))
    first = sensor.piece_index(start)
    return np.unique(np.concatenate([[sensor.piece_class[first]], sensor.piece_class[entered]]))


def best_fit(sensor: SensorFunction, widths: Sequence[float], rotations: Sequence[float],
             final_classes: Sequence[int] | None = None, slack: float = 0.0) -> Residual:
    """The largest residual of the class sequence that fits ``widths`` best (the least largest
    residual over every sequence the part can go through, ending in ``final_classes`` when
    given); ``rotations[k]`` is the gripper's rotation before grasp k (``rotations[0]``, the
    first grasp's, is ignored: the part may start anywhere)."""
    if not widths or len(rotations) != len(widths):
        raise InputError(f'need one rotation per reading and at least one reading; got '
                         f'{len(rotations)} rotations for {len(widths)} widths')
    width = sensor.class_width
    worst: list[Residual | None] = [Residual(0, float(widths[0]), float(w)) for w in width]
    for k in range(1, len(widths)):
        reading = float(widths[k])
        after: list[Residual | None] = [None] * sensor.n_classes
        for cls, so_far in enumerate(worst):
            if so_far is None:
                continue
            for target in reachable_classes(sensor, cls, float(rotations[k]), slack):
                here = Residual(k, reading, float(width[target]))
                path = so_far if so_far.value >= here.value else here
                if after[target] is None or path.value < after[target].value:
                    after[target] = path
        worst = after
    ends = range(sensor.n_classes) if final_classes is None else final_classes
    reached = [worst[c] for c in ends if worst[c] is not None]
    if not reached:
        reached = [r for r in worst if r is not None]
    return min(reached, key=lambda r: r.value)


def leaf_classes(sensor: SensorFunction, orientations: Sequence[float]) -> list[int]:
    """The classes of ``sensor`` at the leaf's candidate ``orientations`` (modulo the period)."""
    period = sensor.period
    out = []
    for phi in orientations:
        gap = np.abs((sensor.class_orientation - phi + period / 2) % period - period / 2)
        out.extend(int(c) for c in np.flatnonzero(gap <= ANGLE_TOL))
    return sorted(set(out))


def catalogue_fit(plan: RecognitionPlan, ident: Identification, reading_error: float = 0.0,
                  angular_accuracy: float = 0.0) -> CatalogueFit:
    """The best fit of the readings of ``ident`` (an on-line run of ``plan``'s tree) among the
    parts of its leaf, each ending at its leaf orientation."""
    tolerance = residual_tolerance(plan.tolerance, reading_error)
    fits = []
    for name in ident.parts:
        sensor = plan.graph.sensors[plan.names.index(name)]
        ends = leaf_classes(sensor, [c.orientation for c in ident.candidates if c.part == name])
        fits.append(CatalogueFit(name, best_fit(sensor, ident.widths, ident.rotations,
                                                ends or None, angular_accuracy), tolerance))
    return min(fits, key=lambda f: f.worst.value)


def check_in_catalogue(plan: RecognitionPlan, ident: Identification, reading_error: float = 0.0,
                       angular_accuracy: float = 0.0,
                       gripper_angles: Sequence[float] = ()) -> CatalogueFit:
    """``catalogue_fit``, raising ``NotInCatalogue`` (with the worst residual in mm and its grasp,
    at ``gripper_angles`` when given) when the readings fit none of the leaf's parts."""
    fit = catalogue_fit(plan, ident, reading_error, angular_accuracy)
    if not fit.fits:
        which = (f"'{fit.part}'" if ident.identified else
                 'any of ' + ', '.join(f"'{p}'" for p in ident.parts) + f" (best '{fit.part}')")
        raise NotInCatalogue(f'the part is not in the catalogue: its jaw widths do not fit '
                             f'{which}, {fit.describe(gripper_angles)}', fit)
    return fit
