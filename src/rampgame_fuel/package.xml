<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rampgame_fuel</name>
  <version>0.1.0</version>
  <description>Fuel for rampgame as MOVESTAR computes it from US EPA MOVES operating modes: the run metrics' fuel and the eco term of the game, one pure model (numpy, its tables as package data).</description>
  <maintainer email="dev@rampgame.invalid">rampgame developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
