"""The catalogue check's core (planning/design: catalogue, catalogue_file, catalogue_report,
recognizability) and the ``orienter catalogue`` verbs, without ROS.

Parts are drawn at random rotations, offsets and scales (and rounded to float32), and the check
must say the same of every copy; the twin pairs E4 (Rao 1993, Thm 5) and E5 (Thm 6) must come
out as exact Theorem 4 groups, and the suggested chamfer must make the recognition planner, run
here on its own, tell each pair apart.
"""

import math

import ezdxf
import numpy as np
import pytest
import yaml

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import gp_shapes, shapes
from orienter_nodes.geometry.diameter import DiameterFunction
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.tolerances import FLOAT32_RTOL
from orienter_nodes.planning.design.catalogue import (
    CataloguePart, check_catalogue, check_part, CheckSettings, CHUNK_PARTS)
from orienter_nodes.planning.design.catalogue_file import (
    catalogue_from_data, read_catalogue, write_catalogue)
from orienter_nodes.planning.design.catalogue_report import report_markdown
from orienter_nodes.planning.design.orientation_classes import grasp_qualities, polygon_runs
from orienter_nodes.planning.design.recognizability import chamfered, suggest_chamfer
from orienter_nodes.planning.design.twin_examples import e4_pair, e5_pair, random_catalogue
from orienter_nodes.planning.mark_placement import points_in_polygon
from orienter_nodes.planning.part_plan import plan_part
from orienter_nodes.planning.registration import boundary_distance
from orienter_nodes.planning.recognition import plan_recognition
from support import REPO_ROOT, run_cli

SEEDS = range(8)
EPS = 1e-4


def placed(points, rng, scale=None):
    """``points`` turned, moved and scaled at random (a part as a catalogue may hold it)."""
    t = rng.uniform(0.0, 2.0 * math.pi)
    rot = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    s = rng.uniform(0.5, 2.0) if scale is None else scale
    return s * np.asarray(points) @ rot.T + rng.uniform(-0.2, 0.2, 2)


def summary(check):
    """What must not depend on the pose of the part."""
    return (check.squeeze.length, check.push_grasp.length, check.stable_orientations,
            dict(check.classes), round(check.period, 6))


# ------------------------------------------------------------------ one part
@pytest.mark.parametrize('seed', SEEDS)
def test_part_check_agrees_with_the_planners_and_with_any_pose(seed):
    rng = np.random.default_rng(seed)
    outline = shapes.random_convex_polygon(int(rng.integers(3, 10)), rng, 0.02)
    part = CataloguePart('p', outline)
    check = check_part(part)
    plan, _ = plan_part(*outline.T, length_tol=1e-6, symmetry_tol=1e-5)
    assert check.squeeze.length == plan.length
    finite = [m for m in plan.margins if math.isfinite(m)]
    assert check.squeeze.max_angle_error == (min(finite) if finite else math.inf)
    runs = polygon_runs(DiameterFunction(convex_hull(outline), length_tol=1e-6))
    assert check.grasp_quality == max(q.quality for q in grasp_qualities(runs))
    # stable and unstable equilibria alternate over a half-turn (Thm 3: minima and maxima)
    assert check.classes.get('stable') == check.classes.get('unstable equilibrium')
    assert check.stable_orientations * math.pi == pytest.approx(
        check.classes['stable'] * check.period)
    moved = placed(outline, rng, scale=1.0).astype(np.float32).astype(float)
    copy = check_part(CataloguePart('p', moved), CheckSettings(coordinate_rtol=FLOAT32_RTOL))
    assert summary(copy) == summary(check)
    assert copy.grasp_quality == pytest.approx(check.grasp_quality, abs=1e-4)
    if check.mark.separation > 0.0:               # the mark's separation is a length of the part
        assert copy.mark.separation == pytest.approx(check.mark.separation, rel=1e-3)


def test_one_squeeze_parts_absorb_any_error_and_marks_separate_poses():
    square = check_part(CataloguePart('square', shapes.regular_polygon(4, 0.02)))
    assert square.squeeze.length == 1 and math.isinf(square.squeeze.max_angle_error)
    assert square.stable_orientations == 1 and square.period == pytest.approx(math.pi / 2)
    # the mark's images over the 4 poses of the two-axis grasp are apart by the separation
    assert square.mark.poses == 4 and square.mark.separation > 0.0
    # the printed mark (radius 2 mm) lies inside the part, on an inset polygon
    corner = np.asarray(square.mark.position)
    assert boundary_distance(corner[None], shapes.regular_polygon(4, 0.02))[0] >= 0.002 - 1e-9
    assert points_in_polygon(corner[None], shapes.regular_polygon(4, 0.02))[0]
    l_shape = check_part(CataloguePart('l', np.array(
        [(0, 0), (0.04, 0), (0.04, 0.01), (0.01, 0.01), (0.01, 0.03), (0, 0.03)])))
    assert l_shape.squeeze.length == 3
    assert math.degrees(l_shape.squeeze.max_angle_error) == pytest.approx(2.70, abs=0.01)


def test_a_plan_that_cannot_absorb_the_tolerance_is_the_limiting_number():
    l_shape = CataloguePart('l', np.array(
        [(0, 0), (0.04, 0), (0.04, 0.01), (0.01, 0.01), (0.01, 0.03), (0, 0.03)]))
    strict = check_catalogue([l_shape], CheckSettings(angular_tolerance=math.radians(40.0)))
    verdict = strict.verdicts[0]
    assert not strict.parts[0].squeeze.found and strict.parts[0].squeeze.reason
    assert verdict.feedable == strict.parts[0].push_grasp.found


def test_curved_parts_get_classes_plans_and_no_mark():
    pie = gp_shapes.pie(0.04, math.radians(20.0))
    check = check_part(CataloguePart('pie', pie.vertices, tuple(pie.bulges)))
    assert check.curved and check.classes['stable'] == 2 and check.classes['semiunstable'] == 2
    assert math.degrees(check.grasp_quality) == pytest.approx(20.0)
    assert check.squeeze.found and check.push_grasp.found
    assert check.mark.separation == 0.0 and 'arcs' in check.mark.reason


# ------------------------------------------------------------------ the catalogue
@pytest.mark.parametrize('seed', range(4))
def test_e4_and_e5_are_exact_groups_among_random_parts(seed):
    rng = np.random.default_rng(seed)
    twins = [*e4_pair(float(rng.uniform(0.05, 0.95))), *e5_pair()]
    moved = [CataloguePart(p.name, placed(p.points, rng, scale=1.0)) for p in twins]
    others = [CataloguePart(f'r{i}', shapes.random_convex_polygon(int(rng.integers(3, 9)), rng,
                                                                   0.02)) for i in range(6)]
    result = check_catalogue(others + moved, workers=1)
    assert sorted(tuple(sorted(g)) for g in result.twins) == [
        ('e4_hexagon', 'e4_triangle'), ('e5_p', 'e5_q')]
    verdicts = {v.part: v for v in result.verdicts}
    for p in twins:
        assert not verdicts[p.name].feedable and 'Theorem 4' in verdicts[p.name].reason
    text = report_markdown(result)
    assert text.count('indistinguishable (Theorem 4)') == 2 and 'e4_hexagon' in text


def test_no_recognition_plan_means_not_feedable_with_the_reason():
    parts = [CataloguePart(f'r{i}', shapes.random_convex_polygon(6, np.random.default_rng(i),
                                                                  0.02)) for i in range(5)]
    result = check_catalogue(parts, CheckSettings(recognition_budget=1e-9), workers=1)
    assert result.recognition_depth == 0
    for check, verdict in zip(result.parts, result.verdicts):
        assert check.squeeze.found and not verdict.feedable
        assert 'no recognition plan' in verdict.reason
    assert check_catalogue(parts[:1], CheckSettings(recognition_budget=1e-9),
                           workers=1).verdicts[0].feedable         # alone: nothing to recognize


def test_worker_processes_give_the_same_check():
    parts = random_catalogue(2 * CHUNK_PARTS + 5, np.random.default_rng(3))
    alone = check_catalogue(parts, workers=1)
    pooled = check_catalogue(parts, workers=2)
    assert pooled.parts == alone.parts and pooled.verdicts == alone.verdicts
    assert pooled.twins == alone.twins and pooled.recognition_depth == alone.recognition_depth


def test_catalogue_refusals():
    square = CataloguePart('s', shapes.regular_polygon(4, 0.02))
    for parts in ([], [square, square], [CataloguePart('', square.points)],
                  [CataloguePart('nan', np.array([(0, 0), (1, math.nan), (0, 1)]))],
                  [CataloguePart('b', square.points, (0.1,))]):
        with pytest.raises(InputError):
            check_catalogue(parts, workers=1)
    with pytest.raises(InputError):
        CheckSettings(sensor_tolerance=-1.0)


# ------------------------------------------------------------------ files
def test_catalogue_file_round_trip_and_dxf(tmp_path):
    pie = gp_shapes.pie(0.03, 0.3)
    parts = [*e5_pair(), CataloguePart('pie', pie.vertices, tuple(pie.bulges))]
    path = write_catalogue(tmp_path / 'c.yaml', parts, sensor_tolerance=2e-4)
    doc = ezdxf.new()
    doc.header['$INSUNITS'] = 4                                   # mm
    doc.modelspace().add_lwpolyline([(0, 0), (30, 0), (30, 20), (0, 20)], close=True)
    doc.saveas(tmp_path / 'plate.dxf')
    data = yaml.safe_load(path.read_text())
    data['parts'].append({'name': 'plate', 'dxf': 'plate.dxf'})
    path.write_text(yaml.safe_dump(data))
    read, options = read_catalogue(path)
    assert options == {'sensor_tolerance': 2e-4}
    assert [p.name for p in read] == ['e5_p', 'e5_q', 'pie', 'plate']
    for a, b in zip(parts, read):
        np.testing.assert_allclose(b.points, a.points)
        assert b.bulges == a.bulges
    np.testing.assert_allclose(np.sort(np.abs(read[3].points), axis=0)[-1], [0.03, 0.02])


@pytest.mark.parametrize('data', [
    {'parts': [{'outline': {'points': [{'x': 0}, {'x': 1}, {'y': 1}]}}]},        # no name
    {'parts': [{'name': 'a'}]},                                                  # no outline
    {'parts': [{'name': 'a', 'outline': {'points': [{'x': 'one'}] * 3}}]},
    {'parts': [{'name': 'a', 'outline': {'points': []}, 'dxf': 'x.dxf'}]},
    {'parts': [{'name': 'a', 'dxf': 'missing.dxf'}]},
    {'parts': []}, {'part': []}, {'parts': [], 'colour': 'red'}, 'text'])
def test_bad_catalogue_files_are_refused_with_a_reason(tmp_path, data):
    with pytest.raises(InputError) as err:
        catalogue_from_data(data, tmp_path)
    assert len(str(err.value)) > 15


# ------------------------------------------------------------------ suggest
def separated(outlines, pair, tolerance=EPS):
    plan = plan_recognition(outlines, tolerance=tolerance, length_tol=1e-6)
    return not any(set(pair) <= set(g.parts) for g in plan.groups)


@pytest.mark.parametrize('pair', [
    'e4_0.2', 'e4_0.5', 'e4_0.8', 'e5'])
def test_suggest_fixes_the_e4_and_e5_pairs(pair):
    a, b = e5_pair() if pair == 'e5' else e4_pair(float(pair.split('_')[1]))
    outlines = {a.name: a.points, b.name: b.points}
    assert not separated(outlines, (a.name, b.name))              # Theorem 4: never, before
    s = suggest_chamfer(a, b, sensor_tolerance=EPS)
    c = s.chamfer
    assert c.leg >= EPS and c.cut > 0.0
    original = outlines[c.part]
    assert len(s.outline) == len(original) + 1
    np.testing.assert_allclose(s.outline, chamfered(original, c.vertex, c.leg))
    np.testing.assert_allclose(original[c.vertex], c.corner)
    # the cut points lie c.leg from the corner, on its two edges
    cut = s.outline[c.vertex:c.vertex + 2]
    np.testing.assert_allclose(np.hypot(*(cut - original[c.vertex]).T), [c.leg, c.leg])
    assert np.hypot(*(cut[1] - cut[0])) == pytest.approx(c.cut)
    changed = dict(outlines, **{c.part: s.outline})
    assert separated(changed, (a.name, b.name))                   # checked here, on its own
    assert s.plan.depth >= 1 and f'{c.leg * 1e3:.3f} mm' in s.describe()


def test_suggest_refuses_curved_parts():
    pie = gp_shapes.pie(0.03, 0.3)
    a, _ = e5_pair()
    with pytest.raises(InputError):
        suggest_chamfer(a, CataloguePart('pie', pie.vertices, tuple(pie.bulges)))


# ------------------------------------------------------------------ the verbs
def test_catalogue_check_and_suggest_verbs(tmp_path):
    out = tmp_path / 'out'
    done = run_cli('catalogue', 'check', str(REPO_ROOT / 'config' / 'catalogue.yaml'),
                   '-o', str(out), '--workers', '1')
    assert done.returncode == 0, done.stderr
    assert 'indistinguishable (Theorem 4): e4_triangle, e4_hexagon' in done.stdout
    report = (out / 'report.md').read_text()
    assert 'Theorem 4' in report and 'e5_q' in report
    assert (out / 'overview.png').stat().st_size > 0
    assert (out / 'pair_e5_p_e5_q.png').stat().st_size > 0
    done = run_cli('catalogue', 'suggest', str(REPO_ROOT / 'config' / 'catalogue.yaml'),
                   '-o', str(out), '--workers', '1')
    assert done.returncode == 0, done.stderr
    assert done.stdout.count('suggestion for') == 2
    parts, _ = read_catalogue(out / 'suggested.yaml')
    assert check_catalogue(parts, workers=1).twins == []       # the changed catalogue
    bad = tmp_path / 'bad.yaml'
    bad.write_text('parts: [{name: a}]\n')
    done = run_cli('catalogue', 'check', str(bad), '-o', str(out))
    assert done.returncode == 3 and 'outline' in done.stderr
