"""The parameters of the ``cell_view`` node (config/cell_view.yaml): what it draws and where,
which must repeat how the drawn nodes are configured (test/test_scene_config.py checks it)."""

from __future__ import annotations

from orienter_nodes.nodes.common import Param

PARAMS = (
    Param('publish_rate', 5.0, 'Rate (Hz) of cell/markers and cell/transforms.', 0.1, 100.0),
    Param('grippers', ['/gripper', '/station_0/gripper', '/station_1/gripper'],
          'Namespace of each gripper whose joint_states, part_shape and part_pose are drawn.'),
    Param('gripper_centres_x', [0.0, 0.2, 0.4], 'World x (m) of each gripper centre, in order '
          '(the gripper nodes\' centre_x).'),
    Param('gripper_centres_y', [0.0, 0.0, 0.0], 'World y (m) of each gripper centre.'),
    Param('jaw_length', 0.2, 'Length of a jaw, m (the gripper nodes\' jaw_length).', 1e-3, 10.0),
    Param('jaw_thickness', 0.005, 'Thickness of a jaw, m.', 1e-4, 1.0),
    Param('cameras', ['/camera', '/cell/camera'],
          'Namespace of each camera whose field and camera/mark are drawn.'),
    Param('camera_centres_x', [0.0, 0.4], 'World x (m) of each camera\'s image centre, in order '
          '(the camera nodes\' centre_x).'),
    Param('camera_centres_y', [0.0, 0.0], 'World y (m) of each camera\'s image centre.'),
    Param('camera_fields_of_view', [0.32, 0.1], 'Width (m) of each camera\'s imaged strip (its '
          'field_of_view).'),
    Param('camera_aspects', [0.75, 0.75], 'Image height over width of each camera (its height '
          '/ width).'),
    Param('belt_stations', ['/station_0', '/station_1'], 'Station namespaces in belt order.'),
    Param('station_pitch', 0.2, 'Distance (m) between the stations along x.', 0.0, 10.0),
    Param('lattice_origin_x', 0.0, 'World x (m) where the hex lattice\'s cell (0, 0) is drawn.'),
    Param('lattice_origin_y', -0.3, 'World y (m) of the hex lattice\'s cell (0, 0).'),
    Param('hex_radius', 0.01, 'Circumradius (m) a lattice cell is drawn with.', 1e-4, 1.0),
    Param('max_modules', 256, 'Most hex modules drawn (one subscription each).', 1, 4096),
    Param('max_outline_points', 1000, 'Most outline points of a drawn part.', 3, 100_000),
    Param('foxglove_port', 0, 'Port of the Foxglove WebSocket server (0: no server).', 0, 65535),
    Param('foxglove_host', '127.0.0.1', 'Address the Foxglove server listens on.'),
)
