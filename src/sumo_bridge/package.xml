<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>sumo_bridge</name>
  <version>0.1.0</version>
  <description>The sumo_bridge node: SUMO via libsumo, simulated radar, deterministic lockstep.</description>
  <maintainer email="dev@rampgame.invalid">rampgame developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rampgame_msgs</exec_depend>
  <exec_depend>rampgame_wire</exec_depend>
  <exec_depend>rampgame_fuel</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
