<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rampgame_run</name>
  <version>0.1.0</version>
  <description>One run of rampgame, in direct mode (SUMO, radar, V2V and the agents in one process) or as the ROS graph (specified once; separate processes, composed, or a launch description): its configuration, its start, the files it leaves; driving one vehicle yourself; the SUMO smoke check.</description>
  <maintainer email="dev@rampgame.invalid">rampgame developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rampgame_cav</exec_depend>
  <exec_depend>sumo_bridge</exec_depend>
  <exec_depend>rampgame_observers</exec_depend>
  <exec_depend>rampgame_wire</exec_depend>
  <exec_depend>rampgame_fuel</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
