"""Plots of curved parts (viz.curved_plots) and the cell's curved parts (orchestrator.config)."""

import math
import pathlib

import ezdxf
import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import gp_shapes
from orienter_nodes.orchestrator import config as cell_config
from orienter_nodes.planning.algorithm_a_prime import plan_step_ramp
from orienter_nodes.planning.push_grasp import plan_push_grasp, push_grasp_function
from orienter_nodes.planning.step_ramp import squeeze_function
from orienter_nodes.viz.curved_plots import curved_plan_figure, plot_curved_plans, RAMP_COLOUR

ROOT = pathlib.Path(__file__).resolve().parents[1]
PIE = gp_shapes.pie(0.04, math.radians(20.0))


def _pie_figure():
    fn, d = squeeze_function(PIE)
    push = push_grasp_function(PIE)
    squeeze_plan, push_plan = plan_step_ramp(fn, diameter=d), plan_push_grasp(PIE)
    return curved_plan_figure('pie', d, fn, squeeze_plan, push, push_plan), fn, squeeze_plan, push_plan


def test_ramps_are_shaded_where_the_transfer_function_is_the_identity():
    fig, fn, _, _ = _pie_figure()
    gamma = fig.axes[1]
    shaded = [p for p in gamma.patches if p.get_facecolor()[:3] == pytest.approx(
        tuple(int(RAMP_COLOUR[i:i + 2], 16) / 255 for i in (1, 3, 5)))]
    spans = sorted((p.get_x(), p.get_x() + p.get_width()) for p in shaded)
    ramps = sorted(piece for s, e, r in zip(fn.starts, fn.ends, fn.ramp) if r
                   for piece in _degrees_within_turn(s, e))
    assert np.allclose(spans, ramps)
    assert len(ramps) >= 2                          # the pie has ramps (its apex on the arc)


def _degrees_within_turn(lo, hi):
    out = []
    for shift in (-2 * math.pi, 0.0, 2 * math.pi):
        a, b = max(lo + shift, 0.0), min(hi + shift, 2 * math.pi)
        if b > a:
            out.append((math.degrees(a), math.degrees(b)))
    return out


def test_both_plans_are_drawn_and_keyed():
    fig, _, squeeze_plan, push_plan = _pie_figure()
    labels = [t.get_text() for t in fig.axes[-1].get_legend().get_texts()]
    assert len([x for x in labels if x.startswith('squeeze ')]) == len(squeeze_plan.gripper_angles)
    assert len([x for x in labels if x.startswith('push-grasp ')]) == len(push_plan.gripper_angles)
    assert 'push-grasp period 360.0°' in fig._suptitle.get_text()


def test_the_outline_is_drawn_at_the_final_orientation_between_the_jaws():
    """The pie, drawn beside the panels at the squeeze plan's final orientation, touches both
    jaws, which are the plan's final width apart (mm)."""
    from matplotlib.patches import Polygon
    fn, d = squeeze_function(PIE)
    plan = plan_step_ramp(fn, diameter=d)
    fig = curved_plan_figure('pie', d, fn, plan, outline=PIE.sample())
    (panel,) = [ax for ax in fig.axes if ax.get_xlabel() == 'along the jaws, x (mm)']
    drawn = [p for p in panel.patches if isinstance(p, Polygon)][0].get_xy()
    half = plan.final_width * 1000 / 2
    assert drawn[:, 1].max() == pytest.approx(half, abs=1e-3)
    assert drawn[:, 1].min() == pytest.approx(-half, abs=1e-3)
    assert sorted(line.get_ydata()[0] for line in panel.lines) == [
        pytest.approx(-half, abs=1e-3), pytest.approx(half, abs=1e-3)]
    assert f'φ = {math.degrees(plan.final_orientations[0]):.1f}°' in panel.get_title()
    assert fig.axes[-1].get_legend() is not None                # the key stays the last axes


def test_plot_writes_png(tmp_path):
    fn, d = squeeze_function(PIE)
    path = plot_curved_plans(tmp_path / 'pie.png', 'pie', d, fn)
    assert path.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_default_config_has_the_pie_and_a_push_grasp():
    cfg = cell_config.load(ROOT / 'config' / 'cell.yaml')
    assert 'pie' in cfg.curved_parts
    assert math.isclose(cfg.curved_parts['pie'].area(), PIE.area())
    assert 'pie' in cfg.sections['orientation']['push_grasp']
    assert 'pie' in cfg.sections['gripper']['push_grasp']


def test_curved_parts_from_a_dxf_file_and_refusals(tmp_path):
    doc = ezdxf.new()
    doc.header['$INSUNITS'] = 4
    doc.modelspace().add_circle((0, 0), 10)
    doc.modelspace().add_line((20, 0), (30, 0))
    doc.saveas(tmp_path / 'bad.dxf')
    base = {'cell': {}, 'nodes': [], 'scenarios': []}
    import yaml
    for spec, words in (({'dxf': 'bad.dxf'}, "curved part 'x'.*open"),
                        ({'wobble': 1}, 'unknown kind'),
                        ({'pie': {'radius': 0.04}}, 'needs')):
        (tmp_path / 'cell.yaml').write_text(yaml.safe_dump({**base, 'curved_parts': {'x': spec}}))
        with pytest.raises(InputError, match=words):
            cell_config.load(tmp_path / 'cell.yaml')
    doc = ezdxf.new()
    doc.header['$INSUNITS'] = 4
    doc.modelspace().add_circle((0, 0), 10)
    doc.saveas(tmp_path / 'disc.dxf')
    (tmp_path / 'cell.yaml').write_text(yaml.safe_dump({**base, 'curved_parts': {
        'disc': {'dxf': 'disc.dxf'}}}))
    disc = cell_config.load(tmp_path / 'cell.yaml').curved_parts['disc']
    assert math.isclose(disc.area(), math.pi * 0.01 ** 2)
    assert np.allclose(disc.centre_of_mass(), 0.0, atol=1e-12)
