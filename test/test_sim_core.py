"""The simulated gripper's mechanics: determinism, friction, sensing, stepping and refusals."""

from dataclasses import fields
import math

import numpy as np
import pymunk
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import rectangle, regular_polygon
from orienter_nodes.sim import GripperConfig, GripperSim, SimState

RECT = rectangle(0.03, 0.01)                 # d(phi) = 0.03 |sin phi| + 0.01 |cos phi|
RECT_MAX = math.atan(3.0)                    # unstable equilibrium: the diagonal is vertical
DEG = math.radians(1.0)


def _relative(sim, outline, phi0, beta=0.3):
    sim.place_part(outline, (0.001, -0.001, beta + phi0))
    result = sim.squeeze(beta)
    sim.release()
    return result


def test_same_seed_same_run_and_noise_is_seeded():
    config = GripperConfig(sensor_noise=1e-4, seed=7)
    runs = []
    for _ in range(2):
        sim = GripperSim(config)
        sim.place_part(regular_polygon(5, 0.015), (0.002, 0.0, 0.4))
        widths = []
        execution = sim.execute_plan([0.0, 1.0], on_step=lambda s: widths.append(s.jaw_width))
        runs.append((execution, widths))
    (a, wa), (b, wb) = runs
    assert a == b and wa == wb                               # bit-identical
    other = GripperSim(config.replace(seed=8))
    other.place_part(regular_polygon(5, 0.015), (0.002, 0.0, 0.4))
    c = other.execute_plan([0.0, 1.0])
    assert c.final_pose == a.final_pose                      # noise does not touch the physics
    assert c.widths != a.widths                              # ... only the readings
    assert all(abs(w - s.true_width) < 6e-4 for w, s in zip(a.widths, a.squeezes))


def test_the_angle_error_turns_each_squeeze_within_its_bound_and_is_seeded():
    """A rectangle squeezed at beta ends flush with the jaws that really closed: at
    beta + e (mod pi) with |e| <= angle_error, seeded, and exactly at beta without the error."""
    bound = math.radians(2.0)
    rng = np.random.default_rng(3)
    errors = []
    for seed in range(6):
        beta = float(rng.uniform(0, 2 * math.pi))
        for error in (0.0, bound):
            sim = GripperSim(GripperConfig(angle_error=error, seed=seed))
            sim.place_part(RECT, (0.0, 0.0, beta + 0.3))
            squeeze = sim.execute_plan([beta]).squeezes[0]
            off = math.remainder(squeeze.pose.psi - beta, math.pi)
            assert abs(off) <= error + 2e-3, (seed, error, off)
            errors.append(off) if error else None
    assert max(map(abs, errors)) > 0.1 * bound                 # the error is there
    assert len(set(round(e, 6) for e in errors)) == len(errors)
    with pytest.raises(InputError, match='>= 0'):
        GripperConfig().replace(angle_error=-0.1)


def test_rest_is_reached_and_the_width_is_read_from_the_jaw_bodies():
    sim = GripperSim()
    result = _relative(sim, RECT, 0.5)
    assert result.settled and result.steps > 0
    assert result.sim_time == pytest.approx(result.steps * sim.config.time_step)
    assert abs(result.relative_orientation) < DEG or abs(result.relative_orientation
                                                         - 2 * math.pi) < DEG
    assert result.width == pytest.approx(0.01, rel=1e-3)     # the short side between the jaws
    low, high = sim.jaws.low, sim.jaws.high
    assert low.body_type == high.body_type == pymunk.Body.DYNAMIC


def test_squeeze_run_yields_every_step_and_the_jaws_only_close():
    sim = GripperSim()
    sim.place_part(RECT, (0.0, 0.0, 1.0))
    run = sim.start_squeeze(0.2)
    states = [event for event in run if isinstance(event, SimState)]
    assert run.result is not None and len(states) == run.result.steps
    widths = np.array([s.jaw_width for s in states])
    step = sim.config.closing_speed * sim.config.time_step
    assert np.diff(widths).min() == pytest.approx(-step)     # closes at the servo's speed
    # never opens while squeezing, except by the overlap recovery after impact (< step / 5)
    assert np.diff(widths).max() < step / 5
    assert widths[-1] - widths.min() < step
    assert {s.phase for s in states} == {'close'}
    released = sim.release()
    assert released.settled and released.width > 0.03        # clear of the part again


def test_gripper_angle_only_shifts_the_outcome():
    """Squeezing at beta maps psi to beta + Gamma(psi - beta) (docs/conventions.md)."""
    sim = GripperSim()
    finals = [_relative(sim, RECT, 0.6, beta=beta).relative_orientation
              for beta in (0.0, 1.1, 4.0)]
    assert np.ptp(finals) < DEG


@pytest.mark.parametrize('offset_deg, mu, wedged', [
    (10.0, 0.0, False), (10.0, 0.1, False), (10.0, 0.3, True), (10.0, 1.0, True),
    (40.0, 0.3, False), (40.0, 1.0, True), (60.0, 1.0, False)])
def test_friction_wedges_within_the_friction_angle(offset_deg, mu, wedged):
    """Deterministic friction model (Rao 1993, Sec. 3.5): the part wedges iff phi0 is within
    alpha = atan(mu) of the unstable equilibrium (the end of its step); otherwise it slides to
    the frictionless fixed point.  For the rectangle the contact chord makes an angle
    |phi - RECT_MAX| with the jaw normal, so that is exactly the friction-cone test."""
    sim = GripperSim(GripperConfig(contact_friction=mu))
    phi0 = RECT_MAX - math.radians(offset_deg)
    final = _relative(sim, RECT, phi0).relative_orientation
    turned = abs(math.remainder(final - phi0, 2 * math.pi))
    if wedged:
        assert turned < DEG                                   # stopped where it was gripped
    else:
        assert abs(math.remainder(final, 2 * math.pi)) < DEG  # Gamma(phi0) = 0


def test_more_friction_never_turns_the_part_further():
    phi0 = RECT_MAX - math.radians(25.0)
    turned = []
    for mu in (0.0, 0.2, 0.4, 0.8):
        final = _relative(GripperSim(GripperConfig(contact_friction=mu)), RECT, phi0)
        turned.append(abs(math.remainder(final.relative_orientation - phi0, 2 * math.pi)))
    assert all(b <= a + DEG for a, b in zip(turned, turned[1:]))
    assert turned[0] > math.radians(40) and turned[-1] < DEG


@pytest.mark.parametrize('outline, reason', [
    ([(0, 0), (0.01, 0), (0.02, 0)], 'line'),
    ([(0, 0), (0.01, 0)], 'at least 3'),
    ([(0, 0), (0.01, 0), (float('nan'), 0.01)], 'finite'),
    (rectangle(0.5, 0.3), 'across'),
    (rectangle(0.03, 0.0002), 'thick'),
])
def test_degenerate_or_out_of_bounds_parts_are_refused(outline, reason):
    with pytest.raises(InputError, match=reason):
        GripperSim().place_part(outline, (0, 0, 0))


@pytest.mark.parametrize('pose', [(0, 0, float('nan')), (0, 0), (0, float('inf'), 0)])
def test_bad_poses_are_refused(pose):
    with pytest.raises(InputError, match='pose'):
        GripperSim().place_part(RECT, pose)


def test_bad_angles_and_plans_are_refused():
    sim = GripperSim()
    with pytest.raises(InputError, match='no part'):
        sim.squeeze(0.0)
    sim.place_part(RECT, (0, 0, 0))
    with pytest.raises(InputError, match='finite'):
        sim.squeeze(float('nan'))
    with pytest.raises(InputError, match='empty'):
        sim.execute_plan([])
    with pytest.raises(InputError, match='gripper angle 1'):
        sim.execute_plan([0.0, float('nan')])
    with pytest.raises(InputError, match='number'):
        sim.execute_plan(['left'])
    with pytest.raises(InputError, match='at most 1000 are accepted'):
        sim.start_plan([0.0] * 1001)
    assert sim.start_plan([0.0] * 1500, max_length=2000) is not None   # the caller's bound holds
    with pytest.raises(InputError, match='at most 3 are accepted'):
        sim.start_plan([0.0] * 4, max_length=3)
    with pytest.raises(InputError, match='reach'):
        sim.place_part(RECT, (0.09, 0.0, 0.0))               # out of the jaws' reach


def _state(sim):
    """What a refusal must not change: the part's pose and hull, the jaws, the gripper angle."""
    hull = [tuple(sim._part.local_to_world(v)) for v in sim._part_shape.get_vertices()]
    return sim.part_pose(), hull, sim.jaws.width(), sim.gripper_angle, sim.time, sim.steps


@pytest.mark.parametrize('outline, pose, reason', [
    (RECT, (0.5, 0.0, 0.0), 'reach'),
    (RECT, (0.0, 1e300, 0.0), 'reaches 1e\\+300 m'),
    (RECT, (1.7e308, -1.7e308, 0.0), 'reaches beyond'),
    (RECT, (0.0, 0.0, 1e17), '1e\\+06 rad'),
    (RECT, (0.0, 0.0, float('nan')), 'finite'),
    ([(0, 0), (0.01, 0)], (0.0, 0.0, 0.0), 'at least 3'),
    (rectangle(0.5, 0.3), (0.0, 0.0, 0.0), 'across'),
])
def test_a_refused_place_leaves_the_part_already_placed(outline, pose, reason):
    sim = GripperSim()
    sim.place_part(regular_polygon(5, 0.015), (0.002, 0.0, 0.4))
    sim.squeeze(0.3)
    before = _state(sim)
    with pytest.raises(InputError, match=reason):
        sim.place_part(outline, pose)
    assert _state(sim) == before
    result = sim.squeeze(0.3)                                # the old part, squeezed again
    assert result.settled and sim.width_fault([result.width]) == ''


def test_angles_are_wrapped_before_use_and_bounded():
    sim = GripperSim()
    sim.place_part(RECT, (0.0, 0.0, 0.2))
    turns = 1000 * 2 * math.pi
    assert sim.start_squeeze(turns + 0.3) is not None
    near, far = GripperSim(), GripperSim()
    for s in (near, far):
        s.place_part(RECT, (0.0, 0.0, 0.2))
    a, b = near.squeeze(0.3), far.squeeze(turns + 0.3)
    assert b.gripper_angle == pytest.approx(0.3, abs=1e-9)
    assert b.width == pytest.approx(a.width, rel=1e-6)
    for angle in (1e17, -1e6 - 1, 1e30):
        with pytest.raises(InputError, match='at most 1e\\+06 rad'):
            sim.start_squeeze(angle)
        with pytest.raises(InputError, match='at most 1e\\+06 rad'):
            sim.start_two_axis(angle, math.pi / 2)
        with pytest.raises(InputError, match='gripper angle 1 of the plan'):
            sim.start_plan([0.0, angle])


def test_width_fault_names_impossible_readings():
    sim = GripperSim()
    sim.place_part(RECT, (0.0, 0.0, 0.2))
    diameter = math.hypot(0.03, 0.01)
    assert sim.width_fault([0.01, 0.03, diameter]) == ''
    for width in (-0.24, 0.0, diameter + 1e-3, float('nan'), 0.5):
        fault = sim.width_fault([0.01, width])
        assert fault.startswith('reading 1 of the jaw width') and 'impossible' in fault, fault
    noisy = GripperSim(GripperConfig(sensor_noise=1e-4))
    noisy.place_part(RECT, (0.0, 0.0, 0.2))
    assert noisy.width_fault([diameter + 5e-4]) == ''        # within 6 sigma of noise


@pytest.mark.parametrize('changes, reason', [
    ({'time_step': 0.0}, 'positive'), ({'contact_friction': -0.1}, '>= 0'),
    ({'squeeze_force': float('nan')}, 'finite'), ({'jaw_drag_time': 1e-4}, 'two time steps'),
    ({'no_such_parameter': 1.0}, 'unknown')])
def test_bad_parameters_are_refused(changes, reason):
    with pytest.raises(InputError, match=reason):
        GripperConfig().replace(**changes)


def test_every_config_field_is_a_described_parameter_and_comes_back():
    params = GripperConfig.parameters()
    assert [name for name, _, _ in params] == [f.name for f in fields(GripperConfig)]
    assert all(description.strip() for _, _, description in params)
    values = {name: default for name, default, _ in params}
    assert GripperConfig.from_values({**values, 'publish_rate': 5.0}) == GripperConfig()
