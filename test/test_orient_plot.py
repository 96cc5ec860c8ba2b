"""The d / Gamma / plan figure is written as a readable PNG."""

from orienter_nodes.geometry import shapes
from orienter_nodes.planning.orient import plan_orientation
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.viz.orientation_plots import plot_diameter_and_squeeze


def test_plot_writes_png(tmp_path):
    squeeze = SqueezeFunction.from_outline(shapes.default_part_set()['isosceles_trapezoid'])
    path = plot_diameter_and_squeeze(squeeze, tmp_path / 'sub' / 'trapezoid.png',
                                     plan=plan_orientation(squeeze))
    data = path.read_bytes()
    assert data[:8] == b'\x89PNG\r\n\x1a\n' and len(data) > 20_000
