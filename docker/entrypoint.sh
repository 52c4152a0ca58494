#!/usr/bin/env bash
# Source ROS 2 Jazzy and the rampgame workspace, then run the command (default: the main job).
set -e
# shellcheck disable=SC1091
source /opt/ros/jazzy/setup.bash
# shellcheck disable=SC1091
source /rampgame/ros_ws/install/setup.bash
export RAMPGAME_REPO=/rampgame
exec "$@"
