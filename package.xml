<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>orienter_nodes</name>
  <version>0.1.0</version>
  <description>
    Parts-feeding cell: sensorless orienting and part-recognition planners (Rao 1993, Goldberg),
    a pymunk-simulated instrumented parallel-jaw gripper, a registration-mark camera and a
    distributed hexagonal metamorphic-robot swarm (Walter, Welch and Amato), as ROS 2 nodes.
  </description>
  <maintainer email="maintainers@orienter.dev">orienter maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- the planner kernel (orienter_nodes/planning/_squeeze_kernel.c) is a C extension -->
  <build_depend>python3-dev</build_depend>

  <!-- ROS packages the nodes, the orchestrator and the CLI import -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>orienter_interfaces</exec_depend>
  <!-- Python libraries, by rosdep key (test/test_package_manifest.py maps imports to keys) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- pymunk (the gripper simulator) is on PyPI only and has no rosdep rule in rosdistro; the
       key follows rosdistro's convention for pip packages and needs a local rosdep source -->
  <exec_depend>python3-pymunk-pip</exec_depend>
  <!-- ezdxf (DXF import of part outlines, geometry/cad_outline.py) likewise -->
  <exec_depend>python3-ezdxf-pip</exec_depend>
  <!-- rosbags (rosbag2 bags in MCAP storage, orienter_nodes/recording) likewise -->
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- foxglove-sdk (the live view's Foxglove WebSocket server, viz/foxglove_view.py) likewise -->
  <exec_depend>python3-foxglove-sdk-pip</exec_depend>

  <!-- the tests read action goal states (action_msgs/GoalStatus) -->
  <test_depend>action_msgs</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <!-- the tests read bags back with an independent reader: mcap and mcap-ros2-support -->
  <test_depend>python3-mcap-pip</test_depend>
  <test_depend>python3-mcap-ros2-support-pip</test_depend>
  <!-- the Foxglove stream's test connects with a plain WebSocket client -->
  <test_depend>python3-websockets</test_depend>
  <!-- the tests open the swarm's animated GIF with Pillow (matplotlib's GIF writer uses it) -->
  <test_depend>python3-pil</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
