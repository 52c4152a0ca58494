<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rampgame_moves</name>
  <version>0.1.0</version>
  <description>US EPA MOVES operating-mode fuel rates (MOVESTAR tables) for rampgame: the run metrics' fuel and the eco term of the game, one model.</description>
  <maintainer email="dev@rampgame.invalid">rampgame developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
