<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rampgame_learning</name>
  <version>0.1.0</version>
  <description>The learning bench of rampgame: a PettingZoo environment over direct mode, its reward, and the trainer of policies for --strategy policy:FILE.</description>
  <maintainer email="dev@rampgame.invalid">rampgame developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rampgame_run</exec_depend>
  <exec_depend>rampgame_cav</exec_depend>
  <exec_depend>sumo_bridge</exec_depend>
  <exec_depend>rampgame_wire</exec_depend>
  <exec_depend>rampgame_fuel</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-gymnasium-pip</exec_depend>
  <exec_depend>python3-sklearn</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
