"""ament_python package orienter_nodes: the nodes, core algorithms, CLI and orchestrator."""

from glob import glob

from setuptools import Extension, find_packages, setup

package_name = 'orienter_nodes'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(include=[package_name, package_name + '.*']),
    # The DDS participant profile every process of the package uses (nodes/dds_profile.py).
    package_data={package_name + '.nodes': ['fastdds_profile.xml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    # The compiled hot path of /plan_orientation (planning/fast_plan.py). No fast-math and no
    # fused multiply-add contraction: the kernel must do the reference's IEEE arithmetic.
    ext_modules=[Extension(package_name + '.planning._squeeze_kernel',
                           ['orienter_nodes/planning/_squeeze_kernel.c'],
                           extra_compile_args=['-O2', '-ffp-contract=off', '-fno-fast-math',
                                               '-std=c11', '-Wall', '-Wextra'])],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='orienter maintainers',
    maintainer_email='maintainers@orienter.dev',
    description='Parts-feeding cell: orienting and recognition planners, simulated gripper, '
                'camera and hex-module swarm as ROS 2 nodes.',
    license='Apache-2.0',
    extras_require={'test': ['pytest', 'hypothesis']},
    entry_points={
        'console_scripts': [
            'orienter = orienter_nodes.cli.main:main',
            'orienter_cell = orienter_nodes.orchestrator.main:main',
            'planner = orienter_nodes.nodes.planner_node:main',
            'hex_world = orienter_nodes.nodes.hex_world_node:main',
            'hex_module = orienter_nodes.nodes.hex_module_node:main',
            'camera = orienter_nodes.nodes.camera_node:main',
            'recognizer = orienter_nodes.nodes.recognizer_node:main',
            'gripper = orienter_nodes.nodes.gripper_node:main',
            'belt = orienter_nodes.nodes.belt_node:main',
            'hull_sensor = orienter_nodes.nodes.hull_sensor_node:main',
            'cell_view = orienter_nodes.nodes.cell_view_node:main',
            'cell_controller = orienter_nodes.nodes.cell_controller_node:main',
        ],
    },
)
