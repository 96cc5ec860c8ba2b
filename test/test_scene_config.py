"""The cell_view's geometry agrees with the nodes it draws, and ``orienter_cell --foxglove``
hands the port to the cell_view node (no ROS graph: the configuration and the node specs)."""

import pytest
import yaml

from orienter_nodes.errors import InputError
from orienter_nodes.orchestrator import config as cell_config
from orienter_nodes.orchestrator.main import build_parser, FOXGLOVE_PORT, with_foxglove
from orienter_nodes.sim.config import GripperConfig
from support import REPO_ROOT


def params(name: str, node: str) -> dict:
    """A node's parameters in a params file (its name, or a wildcard for it, as the key)."""
    data = yaml.safe_load((REPO_ROOT / 'config' / name).read_text())
    key = node if node in data else next(k for k in data if k.endswith(f'/{node}'))
    return data[key]['ros__parameters']


def ros_arg(spec, name: str, default: float) -> float:
    """The value of ``-p name:=value`` among a node spec's ROS arguments."""
    for arg in spec.ros_args:
        if arg.startswith(f'{name}:='):
            return float(arg.split(':=')[1])
    return default


def test_the_view_draws_the_grippers_camera_and_belt_where_the_cell_has_them():
    view = params('cell_view.yaml', 'cell_view')
    belt = params('belt.yaml', 'belt')
    cfg = cell_config.load(str(REPO_ROOT / 'config' / 'cell.yaml'))
    grippers = {('/' + spec.ros_args[spec.ros_args.index('-r') + 1].split(':=')[1].strip('/')
                 if '-r' in spec.ros_args else '') + '/gripper': spec
                for spec in cfg.nodes if spec.module.endswith('gripper_node')}
    assert sorted(view['grippers']) == sorted(grippers)
    for name, x, y in zip(view['grippers'], view['gripper_centres_x'], view['gripper_centres_y']):
        spec = grippers[name]
        file_params = params(spec.params_file.split('/')[-1], 'gripper')
        assert x == ros_arg(spec, 'centre_x', file_params.get('centre_x', 0.0))
        assert y == ros_arg(spec, 'centre_y', file_params.get('centre_y', 0.0))
    assert (view['jaw_length'], view['jaw_thickness']) == (GripperConfig().jaw_length,
                                                           GripperConfig().jaw_thickness)
    cameras = {'/camera': params('camera.yaml', 'camera'),
               '/cell/camera': params('cell_camera.yaml', 'camera')}
    camera_nodes = {('/' + spec.ros_args[spec.ros_args.index('-r') + 1].split(':=')[1].strip('/')
                     if '-r' in spec.ros_args else '') + '/camera'
                    for spec in cfg.nodes if spec.module.endswith('camera_node')}
    assert sorted(view['cameras']) == sorted(cameras) == sorted(camera_nodes)
    for k, name in enumerate(view['cameras']):
        camera = cameras[name]
        assert (view['camera_centres_x'][k], view['camera_centres_y'][k],
                view['camera_fields_of_view'][k]) == \
            (camera['centre_x'], camera['centre_y'], camera['field_of_view'])
        assert view['camera_aspects'][k] == pytest.approx(camera['height'] / camera['width'])
    assert view['belt_stations'] == belt['stations']
    assert view['station_pitch'] == belt['station_pitch']
    assert 'cell_view' in {spec.name for spec in cfg.nodes}


def test_foxglove_gives_the_port_to_the_view_node_only():
    cfg = cell_config.load(str(REPO_ROOT / 'config' / 'cell.yaml'))
    assert build_parser().parse_args(['--foxglove']).foxglove == FOXGLOVE_PORT
    assert build_parser().parse_args(['--foxglove', '9100']).foxglove == 9100
    assert build_parser().parse_args([]).foxglove is None
    specs = with_foxglove(cfg.nodes, 9100)
    changed = [s for s, old in zip(specs, cfg.nodes) if s != old]
    assert [s.name for s in changed] == ['cell_view']
    assert changed[0].ros_args[-2:] == ('-p', 'foxglove_port:=9100')
    assert with_foxglove(cfg.nodes, None) == list(cfg.nodes)
    with pytest.raises(InputError, match="needs the node 'cell_view'"):
        with_foxglove([s for s in cfg.nodes if s.name != 'cell_view'], 9100)
    with pytest.raises(InputError, match='not in 1..65535'):
        with_foxglove(cfg.nodes, 70000)


def test_the_cells_camera_watches_the_last_station_where_the_part_is_verified():
    """The feeder verifies at the last station (``cell.feeder``): the verifying camera's
    inputs are remapped to that station's gripper and its field is centred on it."""
    belt = params('belt.yaml', 'belt')
    camera = params('cell_camera.yaml', 'camera')
    cfg = cell_config.load(str(REPO_ROOT / 'config' / 'cell.yaml'))
    specs = {spec.name: spec for spec in cfg.nodes}
    last = belt['stations'][-1]
    remaps = dict(arg.split(':=') for arg in specs['cell_camera'].ros_args if ':=' in arg)
    assert remaps['/gripper/part_shape'] == f'{last}/gripper/part_shape'
    assert remaps['/gripper/part_pose'] == f'{last}/gripper/part_pose'
    station = specs[last.strip('/')]
    file_params = params(station.params_file.split('/')[-1], 'gripper')
    assert camera['centre_x'] == ros_arg(station, 'centre_x', file_params.get('centre_x', 0.0))
    assert camera['centre_y'] == ros_arg(station, 'centre_y', file_params.get('centre_y', 0.0))
