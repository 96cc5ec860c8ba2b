"""Part outlines from DXF drawings (geometry.cad_outline, ``orienter part import``); the
drawings are written with ezdxf into temporary directories."""

import math

import ezdxf
import numpy as np
import pytest

from orienter_nodes.cli.main import main as orienter
from orienter_nodes.cli.message_yaml import values_from_yaml
from orienter_nodes.errors import InputError
from orienter_nodes.geometry import gp_shapes
from orienter_nodes.geometry.cad_outline import read_dxf_outline
from orienter_nodes.geometry.gp_part import GPPart

MM, INCH = 4, 1          # $INSUNITS codes


def _drawing(tmp_path, name, draw, units=MM):
    doc = ezdxf.new()
    doc.header['$INSUNITS'] = units
    draw(doc.modelspace())
    path = tmp_path / f'{name}.dxf'
    doc.saveas(path)
    return path


def _polyline(part, scale):
    """An LWPOLYLINE of ``part`` in drawing units (``scale`` units per metre)."""
    def draw(msp):
        msp.add_lwpolyline([(x * scale, y * scale, 0, 0, b) for (x, y), b
                            in zip(part.vertices, part.bulges)], format='xyseb', close=True)
    return draw


def _same_part(points, bulges, part, rtol=1e-9):
    got = GPPart.from_bulges(points, bulges)
    assert math.isclose(got.area(), part.area(), rel_tol=rtol)
    assert np.allclose(got.centre_of_mass(), part.centre_of_mass(), atol=rtol * 0.1)


@pytest.mark.parametrize('units, scale', [(MM, 1000.0), (INCH, 1 / 0.0254), (6, 1.0)])
def test_polyline_with_bulges_in_any_units(tmp_path, units, scale):
    part = gp_shapes.filleted_rectangle(0.06, 0.03, 0.005).transformed(0.3, (0.01, -0.02))
    path = _drawing(tmp_path, 'plate', _polyline(part, scale), units)
    points, bulges, _ = read_dxf_outline(path)
    _same_part(points, bulges, part)


def test_line_and_arc_chain_in_any_order_and_direction(tmp_path):
    """A slot: two lines and two half circles, drawn out of order, one line backwards."""
    def draw(msp):
        msp.add_arc((50, 10), 10, 270, 90)
        msp.add_line((0, 20), (50, 20))
        msp.add_line((50, 0), (0, 0))
        msp.add_arc((0, 10), 10, 90, 270)
    points, bulges, what = read_dxf_outline(_drawing(tmp_path, 'slot', draw))
    area = 0.05 * 0.02 + math.pi * 0.01 ** 2
    assert math.isclose(GPPart.from_bulges(points, bulges).area(), area, rel_tol=1e-9)
    assert 'ARC' in what and 'LINE' in what


def test_circle(tmp_path):
    points, bulges, _ = read_dxf_outline(_drawing(
        tmp_path, 'disc', lambda msp: msp.add_circle((3, 4), 12.5)))
    _same_part(points, bulges, gp_shapes.disc(0.0125, (0.003, 0.004)))


@pytest.mark.parametrize('name, draw, words', [
    ('open', lambda msp: (msp.add_line((0, 0), (10, 0)), msp.add_line((10, 0), (10, 10))),
     'open'),
    ('two', lambda msp: (msp.add_circle((0, 0), 5), msp.add_circle((20, 0), 5)),
     '2 closed contours'),
    ('bowtie', lambda msp: msp.add_lwpolyline([(0, 0), (10, 10), (10, 0), (0, 5)], close=True),
     'crosses itself'),
    ('branch', lambda msp: [msp.add_line(a, b) for a, b in
                            [((0, 0), (10, 0)), ((10, 0), (10, 10)), ((10, 10), (0, 0)),
                             ((10, 0), (20, 0))]], 'meet at'),
    ('empty', lambda msp: msp.add_point((0, 0)), 'no closed contour'),
])
def test_bad_drawings_get_a_reason(tmp_path, name, draw, words):
    with pytest.raises(InputError, match=words):
        read_dxf_outline(_drawing(tmp_path, name, draw))


def test_units_unknown_or_missing(tmp_path):
    disc = lambda msp: msp.add_circle((0, 0), 10)  # noqa: E731
    with pytest.raises(InputError, match='does not say its units'):
        read_dxf_outline(_drawing(tmp_path, 'unitless', disc, units=0))
    points, _, _ = read_dxf_outline(_drawing(tmp_path, 'unitless', disc, units=0), units='mm')
    assert math.isclose(np.max(np.abs(points)), 0.01)
    with pytest.raises(InputError, match='unknown'):
        read_dxf_outline(_drawing(tmp_path, 'odd', disc, units=99))


def test_not_a_dxf_file(tmp_path):
    path = tmp_path / 'notes.dxf'
    path.write_text('hello\n')
    with pytest.raises(InputError, match='DXF'):
        read_dxf_outline(path)
    with pytest.raises(InputError, match='cannot read'):
        read_dxf_outline(tmp_path / 'missing.dxf')


def test_cli_prints_the_part_shape_service_call_takes(tmp_path, capsys):
    from orienter_interfaces.msg import PartShape
    from orienter_nodes.cli.message_yaml import set_message_fields
    part = gp_shapes.filleted_rectangle(0.06, 0.03, 0.005)
    path = _drawing(tmp_path, 'plate', _polyline(part, 1000.0))
    assert orienter(['part', 'import', str(path), '--name', 'plate']) == 0
    msg = PartShape()
    set_message_fields(msg, values_from_yaml(capsys.readouterr().out))
    assert msg.name == 'plate'
    points = np.array([(p.x, p.y) for p in msg.outline.points])
    _same_part(points, list(msg.bulges), part, rtol=1e-6)      # float32 points
    assert orienter(['part', 'import', str(tmp_path / 'missing.dxf')]) == 3
    assert 'cannot read' in capsys.readouterr().err


def test_plot_of_an_imported_part_shows_both_plans(tmp_path, capsys):
    part = gp_shapes.pie(0.04, math.radians(20.0))
    path = _drawing(tmp_path, 'pie', _polyline(part, 1000.0))
    assert orienter(['part', 'import', str(path)]) == 0
    (tmp_path / 'pie.yaml').write_text(capsys.readouterr().out)
    png = tmp_path / 'pie.png'
    assert orienter(['plot', str(tmp_path / 'pie.yaml'), '-o', str(png)]) == 0
    out = capsys.readouterr().out
    assert '3 squeeze(s)' in out and '3 push-grasp(s)' in out and 'period 360.0 deg' in out
    assert png.read_bytes()[:4] == b'\x89PNG'
