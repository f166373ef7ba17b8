<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rescue_craft_sim</name>
  <version>0.1.0</version>
  <description>Decision support for launching a rescue craft from an FPSO davit in heavy seas:
    sea and FPSO-motion synthesis, launch dynamics of a conventional davit and a hinged-boom
    concept, operational limits, a latched go/no-go launch advisory and a bridge display.</description>
  <maintainer email="rescue.craft.sim@example.com">rescue_craft_sim maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- What the code imports (test/test_package_layout.py compares this list with the imports
       of rescue_craft_sim/ and launch/, and the test_depends with those of test/). -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-ruamel.yaml</exec_depend>
  <!-- optional: plots (rescue_craft_sim/studies/plots.py) -->
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- pip dependencies (no rosdep key; install with pip, pinned in constraints.txt):
       pip: rosbags      (bags/reader.py: rosbag2 bags without rosbag2)
       pip: numba        (compiled dynamics kernels)
       pip: aiohttp      (bridge_display web server)
       pip: mcap         (bags/writer.py: the crash-safe MCAP writer with CRCs)
       pip: zstandard, lz4 (bag_verify.py: decompress chunks to check their CRCs)
       pip: distributed  (studies/cluster.py: workability / predict on Dask, - -scheduler)
       test, pip: mcap-ros2-support (independent bag reader), selenium (browser test,
       against Debian's chromium and chromium-driver: scripts/install_browser.sh),
       pynmea2 (independent IEC 61162-1 / NMEA 0183 parser for the alert and sensor sentences) -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-catkin-pkg</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
