"""Physical and numerical parameters of the simulated instrumented gripper.

Every number the simulation uses is here, with its unit, so that a node can expose them as
parameters and a test can state which ones it changes.  ``GripperConfig.validated()`` refuses
values the simulation cannot honour, with a sentence a person understands.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
import math
from pathlib import Path

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.transforms import check_axis_angle, MIN_AXIS_SINE

MAX_MODIFIED_GRASP_DELTA = math.radians(5.0)
"""rad: largest accepted ``modified_grasp_delta``; larger ones would skip over the stable
orientations of ordinary parts (Rao 1993, App. A.1 needs delta below every stable-unstable
gap)."""
ANGULAR_ACCURACY = math.radians(1.0)
"""rad: how close to an unstable equilibrium a squeeze of the cell's gripper may start and still
end where the squeeze function says.  Measured (bench/gripper_sim.py, margin table; starts
exactly the margin from an unstable equilibrium, 200 random convex parts of 2-5 cm and 50 nearly
round ones of 50-80 mm): 92.5% / 92% end as predicted at 0.05 deg, 95.5% / 100% at 0.1 deg,
98% / 100% at 0.2 deg, 99% / 100% at 0.5 deg and 100% / 100% at 1 deg, the smallest margin at
which all did.  A plan's step margins must cover it (test_sim_fidelity.py checks >= 99%)."""

DESCRIPTIONS = {
    'time_step': 'Fixed physics time step, s.',
    'solver_iterations': 'pymunk contact/constraint solver iterations per step.',
    'collision_slop': 'Allowed overlap of part and jaws, m.',
    'overlap_time': 'e-folding time of overlap removal, s.',
    'seed': 'Seed of the sensor-noise generator (a fixed seed and time step give a '
            'deterministic run).',
    'squeeze_force': 'Jaw force: closing (and opening) force between the two jaws, N.',
    'squeeze_force_per_mass': 'Heavier parts are squeezed harder: the jaw force is the larger '
                              'of squeeze_force and this times the part mass, N/kg.',
    'closing_speed': 'Jaw speed: free closing speed of the jaws, m/s.',
    'jaw_mass': 'Mass of each jaw, kg.',
    'jaw_length': 'Length of each jaw along its face, m.',
    'jaw_thickness': 'Thickness of each jaw, m.',
    'open_margin': 'Open jaws clear the part by this much, m.',
    'second_axis_angle': 'Two-axis gripper (Rao 1993, App. B): angle of the second jaw pair '
                         'relative to the first, rad (the default of grasp_two_axis).',
    'centring_speed': 'Two-axis gripper: speed of the carriage that centres a braked pair, m/s.',
    'two_axis_iterations': 'Two-axis gripper: solver iterations while a pair is braked.',
    'push_speed': 'Push-grasp (Rao 1993, Sec. 3.4): speed at which the braked pair moves along '
                  'its axis so that the lower jaw pushes the part, m/s.',
    'max_push_distance': 'Push-grasp: the farthest the table lets a push carry the part, m; a '
                         'longer push distance is refused.',
    'areal_density': 'Areal density of the part (uniform), kg/m^2.',
    'drag_time': 'Table drag (quasi-static sliding): a force f moves the part at '
                 'f * drag_time / m, s.',
    'jaw_drag_time': 'e-folding time of the jaw velocity in their guides, s.',
    'contact_friction': 'Coulomb friction coefficient jaw/part (0 = frictionless).',
    'modified_grasp_delta': "Rao's modified grasp (Rao 1993, App. A.1), rad: each squeeze at "
                            'beta is three, at beta, beta - delta and beta (0 = off); keep it '
                            "below the parts' smallest stable-unstable separation.",
    'rest_window': 'Window of the rest test that ends a squeeze, s.',
    'rest_width': 'Rest test: largest change of the mean jaw width between windows, m.',
    'rest_angle': 'Rest test: largest change of the mean part angle between windows, rad.',
    'rest_distance': 'Rest test: largest move of the mean part position between windows, m.',
    'max_squeeze_time': 'Simulated seconds before an unsettled squeeze gives up.',
    'max_release_time': 'Simulated seconds before an unfinished release gives up.',
    'sensor_noise': 'Standard deviation of the jaw-width reading, m (0 = exact).',
    'angular_accuracy': "The gripper's real angle error, rad: a plan's step margins must cover "
                        'it (a squeeze that starts this close to an unstable equilibrium still '
                        'ends as predicted).',
    'angle_error': 'Largest error of a commanded gripper angle, rad: each squeeze and two-axis '
                   'grasp turns the jaws to beta + e, e uniform in +-angle_error (seeded; 0 = '
                   'exact).',
    'min_part_size': 'Smallest part diameter accepted, m.',
    'max_part_size': 'Largest part diameter accepted, m.',
    'min_part_width': 'Thinnest part accepted (smallest jaw width), m.',
    'max_vertices': 'Largest part outline (points) accepted.',
}
"""What each ``GripperConfig`` field means, as a node's parameter description says it."""


@dataclass(frozen=True)
class GripperConfig:
    """Parameters of the simulated gripper (SI units).

    Drive: each jaw pair is a force-controlled actuator (think of a pneumatic gripper): a constant
    closing force ``squeeze_force`` acts between the two jaws and a damper between them limits the
    free closing speed to ``closing_speed``.  The pair floats along its axis, so the first jaw to
    touch the part does not push it across the table: it waits for the second one (the pure
    squeeze of Rao 1993, Sec. 1.4, assumption 8, realised physically rather than assumed).

    Table: the part lies flat on a table seen from above (no gravity in the plane).  Quasi-static
    sliding (Rao 1993, Sec. 1.4, assumption 5) is modelled as strong viscous drag on the part in
    its inertia-free limit (``part.table_drag``): a force f moves it at f * drag_time / m.  The
    jaws slide in their guides with a much weaker drag (``jaw_drag_time``), so that a jaw
    pushing on its own meets no resistance from its partner and the pair centres itself on the
    part.  A part turns at (jaw force * slope of its diameter function) * drag_time / I: the
    torque grows with the part's size, I with its fourth power, so heavy parts get a jaw force
    that grows with their mass (``squeeze_force_per_mass``, ``part.squeeze_force``).
    """

    # Integration.
    time_step: float = 2e-3                 # s, fixed physics step
    solver_iterations: int = 10             # pymunk contact/constraint iterations per step
    collision_slop: float = 1e-6            # m, allowed overlap (pymunk's default is for pixels)
    overlap_time: float = 0.01              # s, e-folding time of overlap removal (keep ~5 steps)
    seed: int = 0                           # seeds the sensor-noise generator

    # Actuation (per jaw pair).
    squeeze_force: float = 0.01             # N, closing (and opening) force between the jaws
    squeeze_force_per_mass: float = 2.0     # N/kg: heavier parts are squeezed with this times
                                            # their mass (part.squeeze_force)
    closing_speed: float = 0.05             # m/s, free closing speed set by the drive's damper
    jaw_mass: float = 1e-3                  # kg, each jaw
    jaw_length: float = 0.2                 # m, along the jaw; the part must stay within it
    jaw_thickness: float = 0.005            # m
    open_margin: float = 0.003              # m, open jaws clear the part's circle by this much

    # Two-axis gripper (Rao 1993, App. B; GripperSim.start_two_axis): a second jaw pair at
    # ``second_axis_angle`` to the first closes after it.  After its squeeze each pair is
    # braked (JawPair.lock: its separation locked) and its carriage carries it, part clamped,
    # at ``centring_speed`` until the pair is centred on the gripper centre.
    second_axis_angle: float = 1.5707963267948966   # rad, second pair relative to the first
    centring_speed: float = 0.003           # m/s, speed of the carriage of a braked pair
    two_axis_iterations: int = 40           # solver iterations while a pair is braked (the
                                            # wedged part needs them to stay out of the jaws)

    # Push-grasp (Rao 1993, Sec. 3.4; GripperSim._push_grasp_steps): the open pair is braked
    # and the gripper moves along its +y axis at ``push_speed``: the lower jaw pushes the part the
    # push distance (by default the part's bound, geometry.push_distance), then the jaws close.
    push_speed: float = 0.05                # m/s (the table is quasi-static: speed-free)
    max_push_distance: float = 1.0          # m, the table's extent along a push

    # Part and table.
    areal_density: float = 10.0             # kg/m^2, uniform (4 mm aluminium plate is ~10.8)
    drag_time: float = 0.002                # s, table drag: a force f moves the part at
                                            # f * drag_time / m (part.table_drag)
    jaw_drag_time: float = 1.0              # s, e-folding time of the jaws' velocity (guides)
    contact_friction: float = 0.0           # Coulomb coefficient jaw/part (0 = frictionless)

    # Modified grasp (Rao 1993, App. A.1; GripperSim._squeeze_steps): every squeeze at beta
    # becomes three, at beta, beta - delta and beta again, so that a part stopped by zero torque
    # at a unilaterally unstable orientation (Rao 1993, Sec. 1.4.4) is moved on as Gamma
    # predicts.  0 = off.  Keep it below the smallest distance between a stable orientation and
    # an unstable equilibrium of the parts in use (App. A.1's delta'); at most
    # MAX_MODIFIED_GRASP_DELTA.
    modified_grasp_delta: float = 0.0       # rad

    # Rest detection (see GripperSim._single_squeeze_steps): a squeeze ends when, between two
    # consecutive windows of ``rest_window`` seconds, the window mean of the jaw width changed
    # less than ``rest_width``, the mean angle of the part less than ``rest_angle`` and its
    # position (at the window ends) less than ``rest_distance``, and both jaws pressed on the
    # part at the end of both windows.  ``rest_distance`` is looser: between frictionless jaws
    # the part is free to slide along them, and solver chatter makes it creep that way at
    # ~1e-5 m/s.
    rest_window: float = 0.2                # s
    rest_width: float = 1e-6                # m
    rest_angle: float = 1e-4                # rad
    rest_distance: float = 2e-5             # m
    max_squeeze_time: float = 20.0          # s of simulated time before a squeeze gives up
    max_release_time: float = 5.0           # s of simulated time before a release gives up

    # Sensing and accuracy.
    sensor_noise: float = 0.0               # m, standard deviation of the jaw-width reading
    angular_accuracy: float = ANGULAR_ACCURACY      # rad, see ANGULAR_ACCURACY
    angle_error: float = 0.0                # rad, the real error: uniform in +-angle_error

    # Input bounds.
    min_part_size: float = 1e-3             # m, smallest accepted part diameter
    max_part_size: float = 0.08             # m, largest accepted part diameter
    min_part_width: float = 1e-3            # m, thinnest accepted part (smallest jaw width)
    max_vertices: int = 512                 # largest accepted outline

    def validated(self) -> 'GripperConfig':
        """Return self if every parameter is usable, else raise InputError naming the problem."""
        positive = ('time_step', 'collision_slop', 'overlap_time', 'squeeze_force',
                    'closing_speed', 'jaw_mass', 'jaw_length', 'jaw_thickness', 'open_margin',
                    'areal_density', 'drag_time', 'jaw_drag_time',
                    'centring_speed', 'push_speed', 'max_push_distance',
                    'rest_window', 'rest_width', 'rest_angle', 'rest_distance',
                    'max_squeeze_time',
                    'max_release_time',
                    'min_part_size', 'max_part_size', 'min_part_width', 'angular_accuracy')
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(f'gripper parameter {f.name} must be a number, got {value!r}')
            if not math.isfinite(value):
                raise InputError(f'gripper parameter {f.name} must be finite, got {value!r}')
            if f.name in positive and value <= 0:
                raise InputError(f'gripper parameter {f.name} must be positive, got {value!r}')
        for name in ('solver_iterations', 'two_axis_iterations', 'max_vertices'):
            value = getattr(self, name)
            if int(value) != value or value < 1:
                raise InputError(f'gripper parameter {name} must be a whole number >= 1, '
                                 f'got {value!r}')
        if not 0 <= self.modified_grasp_delta <= MAX_MODIFIED_GRASP_DELTA:
            raise InputError(f'modified_grasp_delta {self.modified_grasp_delta!r} rad must be '
                             f'0 (off) or positive and at most {MAX_MODIFIED_GRASP_DELTA:.4f} '
                             'rad (5 degrees): it must stay below the smallest distance between '
                             'a stable and an unstable orientation of the parts (Rao 1993, '
                             'App. A.1)')
        for name in ('contact_friction', 'sensor_noise', 'squeeze_force_per_mass',
                     'angle_error'):
            if getattr(self, name) < 0:
                raise InputError(f'gripper parameter {name} must be >= 0, '
                                 f'got {getattr(self, name)!r}')
        check_axis_angle(self.second_axis_angle, f'; |sin| must be at least {MIN_AXIS_SINE}',
                         subject=f'second_axis_angle {self.second_axis_angle}')
        if self.min_part_size >= self.max_part_size:
            raise InputError('min_part_size must be smaller than max_part_size')
        if self.max_part_size + 2 * self.open_margin > self.jaw_length / 2:
            raise InputError(f'jaw_length {self.jaw_length} m is too short for parts up to '
                             f'{self.max_part_size} m: it must be at least '
                             f'2 * (max_part_size + 2 * open_margin)')
        for name in ('jaw_drag_time', 'overlap_time', 'rest_window'):
            if getattr(self, name) < 2 * self.time_step:
                raise InputError(f'{name} {getattr(self, name)} s must be at least two time '
                                 f'steps ({2 * self.time_step} s)')
        if self.max_squeeze_time < self.rest_window or self.max_release_time < self.rest_window:
            raise InputError('max_squeeze_time and max_release_time must be at least rest_window')
        return self

    @property
    def rest_steps(self) -> int:
        """Number of physics steps in the rest window."""
        return max(1, math.ceil(self.rest_window / self.time_step - 1e-9))

    @classmethod
    def from_params_file(cls, path, node: str = 'gripper') -> 'GripperConfig':
        """The validated config a ROS parameter file gives ``node`` (e.g. config/gripper.yaml).

        Reads ``node: ros__parameters:`` and keeps the entries named like fields (the node's
        other parameters are ignored); fields the file does not set keep their defaults, as in
        the gripper node.  Lets scripts and tests run the cell's gripper without ROS.
        """
        import yaml     # only here: the core config needs no YAML otherwise
        try:
            params = yaml.safe_load(Path(path).read_text())[node]['ros__parameters']
        except (OSError, yaml.YAMLError, KeyError, TypeError) as exc:
            raise InputError(f'cannot read the ros__parameters of node {node!r} from {path}: '
                             f'{exc}') from None
        return cls.from_values(params)

    @classmethod
    def parameters(cls) -> tuple[tuple[str, object, str], ...]:
        """(name, default, description) of every field, in field order: the gripper's parameters.

        ``from_values`` is the way back, from parameter values to a config.
        """
        default = cls()
        return tuple((f.name, getattr(default, f.name), DESCRIPTIONS[f.name])
                     for f in fields(cls))

    @classmethod
    def from_values(cls, values) -> 'GripperConfig':
        """The validated config from a mapping of parameter values (e.g. a node's parameters).

        Keeps the entries named like fields and ignores the others; fields the mapping does not
        set keep their defaults.
        """
        names = {f.name for f in fields(cls)}
        return cls().replace(**{k: v for k, v in values.items() if k in names})

    def replace(self, **changes) -> 'GripperConfig':
        """Return a validated copy with some parameters changed."""
        unknown = set(changes) - {f.name for f in fields(self)}
        if unknown:
            raise InputError(f'unknown gripper parameters: {", ".join(sorted(unknown))}')
        return GripperConfig(**{**asdict(self), **changes}).validated()
