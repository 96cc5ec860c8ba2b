"""One parallel-jaw pair: two dynamic jaw bodies on one axis of the gripper frame.

The pair is a reusable unit: a gripper holds one (or, for a two-axis gripper, a second one at a
configured ``axis_offset``).  Each jaw is a dynamic body whose contact face is the line through
its body origin; a pymunk ``GrooveJoint`` keeps it on the pair's axis and its infinite moment
keeps the face parallel to the axis's normal.  The jaws are never moved kinematically while they
act: the drive is a force-limited position servo between the two jaws, a pymunk ``PinJoint``
whose target distance is the commanded gap, whose ``max_bias`` caps the closing (or opening)
speed and whose ``max_force`` caps the squeeze force.  A squeeze commands gap 0, so once both
jaws touch the part the servo pushes with exactly ``squeeze_force``.  The servo acts between the
jaws only, so the pair floats along its axis: the first jaw to touch the part stops and waits for
the other, and the part is squeezed, not pushed across the table (Rao 1993, Sec. 1.4,
assumption 8).

Two-axis grasps (Rao 1993, App. B) add a brake and a carriage: once a pair has squeezed,
``lock`` stops its jaws and freezes their separation (kinematic bodies at rest, a self-locking
drive: the closing itself stays force-limited), and ``carry`` moves the braked pair along its
axis at a limited speed until it is centred on the gripper centre, the clamped part with it.
"""

from __future__ import annotations

import enum
import math

import pymunk

from orienter_nodes.sim.config import GripperConfig

# Collision group shared by every jaw: jaws never collide with each other.
JAW_GROUP = 1
LOCK_PLAY = 4.0
"""A braked pair backs off by this many collision slops (m) so that the part is not pinched."""


class Drive(enum.Enum):
    """Command of a jaw pair's actuator."""

    CLOSE = 1
    OPEN = -1
    HOLD = 0


class JawPair:
    """Two jaws closing toward the gripper centre along the frame's (rotated) y-axis.

    ``axis_offset`` (rad) turns the pair's axis relative to the gripper frame: 0 for the primary
    pair; a second pair of a two-axis gripper uses its configured angle.  Jaw ``low`` sits on the
    negative side of the axis, jaw ``high`` on the positive side; the width is the distance
    between their faces measured from the two bodies' positions.
    """

    def __init__(self, space: pymunk.Space, frame: pymunk.Body, config: GripperConfig,
                 axis_offset: float = 0.0) -> None:
        self.config = config
        self.frame = frame
        self._set_axis(axis_offset)
        half = config.jaw_length / 2
        t = config.jaw_thickness
        self.low = self._make_jaw(space, [(-half, 0.0), (half, 0.0), (half, -t), (-half, -t)])
        self.high = self._make_jaw(space, [(-half, 0.0), (-half, t), (half, t), (half, 0.0)])
        self.servo = pymunk.PinJoint(self.low, self.high, (0, 0), (0, 0))
        self.force = config.squeeze_force      # N, the servo's force limit (``set_force``)
        self.servo.max_force = self.force
        self.servo.max_bias = config.closing_speed
        space.add(self.servo)
        self.locked = False        # True while braked (``lock``)
        self._play = 0.0           # m, separation still to add on the next ``carry``
        self.place(config.jaw_length / 4)

    def _make_jaw(self, space: pymunk.Space, box) -> pymunk.Body:
        body = pymunk.Body(self.config.jaw_mass, math.inf)
        shape = pymunk.Poly(body, box)
        shape.friction = self.config.contact_friction
        shape.elasticity = 0.0
        shape.filter = pymunk.ShapeFilter(group=JAW_GROUP)
        joint = pymunk.GrooveJoint(self.frame, body, *self._groove_ends(), (0, 0))
        space.add(body, shape, joint)
        return body

    def _set_axis(self, axis_offset: float) -> None:
        """Set ``axis_offset`` and the pair's closing axis in the frame, (-sin, cos) of it."""
        self.axis_offset = float(axis_offset)
        c, s = math.cos(self.axis_offset), math.sin(self.axis_offset)
        self._axis_local = (-s, c)

    def _groove_ends(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """Ends of each jaw's groove in the frame: +-jaw_length along the axis (past any open
        position)."""
        ax, ay = self._axis_local
        groove = self.config.jaw_length
        return (-groove * ax, -groove * ay), (groove * ax, groove * ay)

    # Geometry -------------------------------------------------------------------------------

    @property
    def angle(self) -> float:
        """World angle of the pair's jaws (the gripper angle plus the pair's offset)."""
        return self.frame.angle + self.axis_offset

    def axis(self) -> pymunk.Vec2d:
        """Unit vector of the closing axis in the world, from jaw ``low`` to jaw ``high``."""
        return self._axis

    def width(self) -> float:
        """Distance between the jaw faces, from the jaw bodies' positions (the true width)."""
        low, high = self.low.position, self.high.position
        return (high.x - low.x) * self._axis.x + (high.y - low.y) * self._axis.y

    def centre(self) -> tuple[float, float]:
        """World point midway between the two jaw faces (the pair floats along its axis, and a
        push-grasp moves the gripper, so this is not always the gripper's home centre)."""
        low, high = self.low.position, self.high.position
        return (float(low.x + high.x) / 2, float(low.y + high.y) / 2)

    def closing_rate(self) -> float:
        """Rate at which the width shrinks, m/s (positive while closing)."""
        return -(self.high.velocity - self.low.velocity).dot(self.axis())

    def presses(self, part: pymunk.Body) -> bool:
        """True if both jaws pushed on ``part`` during the last step (non-zero contact impulse)."""
        pressing = _pushing_on(part)
        return self.low in pressing and self.high in pressing

    # Motion ---------------------------------------------------------------------------------

    def place(self, half_gap: float) -> None:
        """Put the open jaws at +-half_gap about the gripper centre, at rest, square to the axis.

        Only for an open gripper in free space (the caller checks that the part is clear): this
        is the arm moving the gripper, not the jaws acting on the part.  Call it after every
        change of the frame's angle.
        """
        self._axis = axis = pymunk.Vec2d(*self._axis_local).rotated(self.frame.angle)
        centre = self.frame.position
        for body, sign in ((self.low, -1.0), (self.high, 1.0)):
            body.position = centre + axis * (sign * half_gap)
            body.angle = self.angle
            body.velocity = (0.0, 0.0)
            body.angular_velocity = 0.0
        self.command(Drive.HOLD)

    def command(self, drive: Drive, gap: float = 0.0) -> None:
        """Set the servo: CLOSE to gap 0, OPEN to ``gap`` (m), HOLD at the current width."""
        if drive is Drive.CLOSE:
            self.servo.distance = 0.0
        elif drive is Drive.OPEN:
            self.servo.distance = float(gap)
        else:
            self.servo.distance = self.width()

    def float_free(self) -> None:
        """The pair floats along its axis (the default): only the servo between the jaws acts."""
        self._unlock()
        self.servo.max_force = self.force

    def set_force(self, force: float) -> None:
        """Squeeze (and open) with at most ``force`` N from now on."""
        self.force = float(force)
        self.servo.max_force = self.force

    def items(self) -> list:
        """Every pymunk object of the pair (bodies, shapes, constraints): to add or remove it."""
        return [self.servo, self.low, self.high, *self.low.shapes, *self.high.shapes,
                *self._grooves()]

    def carry(self, speed: float) -> float:
        """Move the braked pair one step toward the centred position; the offset left, m.

        The braked pair rides on the gripper's carriage, a position-controlled drive along the
        pair's axis: both jaws move together at ``speed`` at most (the last step lands exactly
        on the centre), carrying the clamped part without changing the separation.
        """
        offset = self.offset()
        step = self.config.time_step
        velocity = -max(-speed, min(speed, offset / step))
        spread, self._play = self._play / (2 * step), 0.0
        for jaw, sign in ((self.low, -1.0), (self.high, 1.0)):
            v = velocity + sign * spread
            jaw.velocity = (self._axis.x * v, self._axis.y * v)
        return abs(offset + velocity * step)

    def push(self, speed: float) -> None:
        """Move the braked pair along its axis (from ``low`` to ``high``) at ``speed`` m/s until
        told otherwise, separation unchanged: the lower jaw pushes the part (a push-grasp)."""
        self._play = 0.0
        for jaw in (self.low, self.high):
            jaw.velocity = (self._axis.x * speed, self._axis.y * speed)

    def touches(self, part: pymunk.Body) -> bool:
        """True if jaw ``low`` pushed on ``part`` during the last step."""
        return self.low in _pushing_on(part)

    def lock(self) -> None:
        """Brake the pair's separation where it is (App. B: the first pair holds).

        The jaws stop and become kinematic bodies at rest (a self-locking drive), moved only by
        ``carry``: an iterative solver's soft constraint would let the table's drag on a
        carried part, or the second pair's wedging forces, spread them and turn the part.
        ``float_free`` releases the brake.
        """
        if self.locked:
            return
        # The first carry step backs the jaws off by LOCK_PLAY * collision_slop: two braked
        # jaws on a part that overlaps them would squeeze it out sideways (and turn it).
        self._play = LOCK_PLAY * self.config.collision_slop
        space = self.low.space
        space.remove(self.servo, *self._grooves())
        for jaw in (self.low, self.high):
            jaw.velocity = (0.0, 0.0)
            jaw.body_type = pymunk.Body.KINEMATIC
        self.locked = True

    def _unlock(self) -> None:
        if not self.locked:
            return
        for jaw in (self.low, self.high):
            jaw.body_type = pymunk.Body.DYNAMIC
            jaw.mass = self.config.jaw_mass
            jaw.moment = math.inf
            jaw.velocity = (0.0, 0.0)
        self.low.space.add(self.servo, *self._grooves())
        self.locked = False

    def _grooves(self) -> list:
        return [c for jaw in (self.low, self.high) for c in jaw.constraints
                if isinstance(c, pymunk.GrooveJoint)]

    def offset(self) -> float:
        """Signed distance of the jaws' midpoint from the gripper centre along the axis, m."""
        low, high = self.low.position, self.high.position
        mid = pymunk.Vec2d((low.x + high.x) / 2, (low.y + high.y) / 2)
        return (mid - self.frame.position).dot(self._axis)

    def set_axis_offset(self, axis_offset: float, half_gap: float) -> None:
        """Turn the open pair to ``axis_offset`` in the frame and place it at +-half_gap."""
        self._set_axis(axis_offset)
        ends = self._groove_ends()
        for joint in self._grooves():
            joint.groove_a, joint.groove_b = ends
        self.place(half_gap)


def _pushing_on(part: pymunk.Body) -> set:
    """The bodies that pushed on ``part`` during the last step (non-zero contact impulse)."""
    pressing = set()

    def collect(arbiter: pymunk.Arbiter) -> None:
        if arbiter.total_impulse.length > 0.0:
            pressing.update(arbiter.bodies)

    part.each_arbiter(collect)
    return pressing
