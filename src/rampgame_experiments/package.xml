<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rampgame_experiments</name>
  <version>0.1.0</version>
  <description>The experiments of rampgame: the paper's grid as sweeps (local or on a Dask cluster), parameter overrides and variants, the sensitivity study, reports, safety tables, and metrics and figures from a recorded bag.</description>
  <maintainer email="dev@rampgame.invalid">rampgame developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rampgame_run</exec_depend>
  <exec_depend>rampgame_observers</exec_depend>
  <exec_depend>rampgame_wire</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>rampgame_cav</exec_depend>
  <exec_depend>rampgame_fuel</exec_depend>
  <exec_depend>sumo_bridge</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-rosbags-pip</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
