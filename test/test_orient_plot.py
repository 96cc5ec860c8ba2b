"""The orientation figure: written as a PNG, and it shows what its caption says, backend intact."""

import math
import subprocess
import sys
import textwrap

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.patches import Polygon
import numpy as np
import pytest

from orienter_nodes.geometry import shapes
from orienter_nodes.planning.orient import plan_orientation
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.viz.orientation_plots import orientation_figure, plot_diameter_and_squeeze


def _figure(name, outline=None):
    outline = shapes.default_part_set()[name] if outline is None else outline
    squeeze = SqueezeFunction.from_outline(outline)
    plan = plan_orientation(squeeze)
    fig = orientation_figure(squeeze, plan, name=name, outline=outline)
    FigureCanvasAgg(fig).draw()
    return fig, squeeze, plan


def _panels(fig):
    return [ax for ax in fig.axes if ax.axison]


def test_plot_writes_png(tmp_path):
    squeeze = SqueezeFunction.from_outline(shapes.default_part_set()['isosceles_trapezoid'])
    path = plot_diameter_and_squeeze(squeeze, tmp_path / 'sub' / 'trapezoid.png',
                                     plan=plan_orientation(squeeze), name='isosceles_trapezoid')
    data = path.read_bytes()
    assert data[:8] == b'\x89PNG\r\n\x1a\n' and len(data) > 20_000


@pytest.mark.parametrize('name', ['l_shape', 'isosceles_trapezoid', 'regular_hexagon'])
def test_the_figure_has_three_panels_with_the_parts_name_and_widths_in_mm(name):
    fig, squeeze, plan = _figure(name)
    diameter, gamma, outline = _panels(fig)
    assert len(fig.axes) == 4                               # three panels and the key
    assert name in fig._suptitle.get_text()
    assert f'plan of {plan.length} squeeze' in fig._suptitle.get_text()
    assert diameter.get_ylabel() == 'jaw width d(φ) (mm)'
    assert 'Γ(φ)' in gamma.get_ylabel() and 'φ' in gamma.get_xlabel()
    assert '(mm)' in outline.get_xlabel() and '(mm)' in outline.get_ylabel()
    curve = diameter.lines[0].get_ydata()
    phi = np.radians(diameter.lines[0].get_xdata())
    assert np.allclose(curve, squeeze.diameter(phi) * 1000.0)     # the widths are in mm


@pytest.mark.parametrize('name', ['l_shape', 'triangle_345', 'random_12gon'])
def test_the_key_names_every_squeeze_with_its_gripper_angle_and_covers_no_panel(name):
    fig, _, plan = _figure(name)
    key = fig.axes[3].get_legend()
    labels = [text.get_text() for text in key.get_texts()]
    squeezes = [label for label in labels if label.startswith('squeeze ')]
    assert len(squeezes) == plan.length
    for k, (label, beta) in enumerate(zip(squeezes, plan.gripper_angles)):
        assert label.startswith(f'squeeze {k + 1} at gripper angle β = '
                                f'{math.degrees(beta):.1f}°')
    assert f'final width {plan.final_width * 1000:.3f} mm' in labels
    assert any('stable orientations' in label for label in labels)
    renderer = fig.canvas.get_renderer()
    box = key.get_window_extent(renderer)
    assert not any(box.overlaps(ax.get_window_extent(renderer)) for ax in _panels(fig))
    gamma = _panels(fig)[1]
    marks = [t.get_text() for t in gamma.texts]                # the angles on Gamma itself
    assert marks == [f'{k + 1}: β = {math.degrees(b):.1f}°'
                     for k, b in enumerate(plan.gripper_angles)]


@pytest.mark.parametrize('seed', range(4))
def test_the_outline_is_drawn_between_the_jaws_at_the_final_width(seed):
    """At a random rotation, offset and scale the part is drawn touching both jaws, which are
    the final width apart (mm)."""
    rng = np.random.default_rng(seed)
    base = shapes.default_part_set()['l_shape']
    turn, scale = rng.uniform(0, 2 * math.pi), rng.uniform(0.5, 3.0)
    c, s = math.cos(turn), math.sin(turn)
    outline = scale * base @ np.array([[c, s], [-s, c]]) + rng.uniform(-1, 1, 2)
    fig, squeeze, plan = _figure('moved_l_shape', outline)
    panel = _panels(fig)[2]
    drawn = [p for p in panel.patches if isinstance(p, Polygon)][0].get_xy()
    half = plan.final_width * 1000.0 / 2
    assert drawn[:, 1].max() == pytest.approx(half, rel=1e-6)
    assert drawn[:, 1].min() == pytest.approx(-half, rel=1e-6)
    jaws = [line.get_ydata()[0] for line in panel.lines]
    assert sorted(jaws) == [pytest.approx(-half), pytest.approx(half)]
    assert f'{plan.final_width * 1000:.2f} mm' in [t.get_text() for t in panel.texts]
    assert plan.final_width == pytest.approx(scale * plan_orientation(base).final_width, rel=1e-6)


def test_importing_and_plotting_keep_the_users_backend(tmp_path):
    """In a fresh interpreter whose user chose the 'svg' backend: import viz, plot, check."""
    script = textwrap.dedent(f'''
        import matplotlib
        matplotlib.use('svg')
        from orienter_nodes.viz.orientation_plots import plot_diameter_and_squeeze
        after_import = matplotlib.get_backend()
        from orienter_nodes.geometry import shapes
        from orienter_nodes.planning.orient import plan_orientation
        from orienter_nodes.planning.squeeze import SqueezeFunction
        squeeze = SqueezeFunction.from_outline(shapes.default_part_set()['square'])
        path = plot_diameter_and_squeeze(squeeze, {str(tmp_path / 'square.png')!r},
                                         plan=plan_orientation(squeeze))
        print(after_import, matplotlib.get_backend(), path.read_bytes()[:4] == b'\\x89PNG')
    ''')
    out = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                         check=True, timeout=120)
    assert out.stdout.split() == ['svg', 'svg', 'True']
