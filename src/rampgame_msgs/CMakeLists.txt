cmake_minimum_required(VERSION 3.10)
project(rampgame_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/CavCommands.msg"
  "msg/DriverInput.msg"
  "msg/GameDecision.msg"
  "msg/GameDecisions.msg"
  "msg/GameInvitations.msg"
  "msg/GameResponses.msg"
  "msg/RadarDetections.msg"
  "msg/RunStatus.msg"
  "msg/ScenarioInfo.msg"
  "msg/StepInfo.msg"
  "msg/VehicleStates.msg"
  DEPENDENCIES std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
