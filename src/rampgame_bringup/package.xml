<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rampgame_bringup</name>
  <version>0.1.0</version>
  <description>How rampgame starts: the rampgame command (a parser over the subcommands of the run, experiments and learning packages) and the launch file of a run's graph.</description>
  <maintainer email="dev@rampgame.invalid">rampgame developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rampgame_run</exec_depend>
  <exec_depend>rampgame_experiments</exec_depend>
  <exec_depend>rampgame_learning</exec_depend>
  <exec_depend>launch</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
