"""The d / Gamma / plan figure is written as a readable PNG, without touching the backend."""

import subprocess
import sys
import textwrap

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
