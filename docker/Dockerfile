# rampgame on a stock ROS 2 Jazzy image: ROS from the distribution's apt packages, SUMO from
# PyPI, the workspace built with colcon, the graph run with `ros2 run`.
# Build from the repository root:   docker build -f docker/Dockerfile -t rampgame .
# Run the main job:                 docker run --rm -v "$PWD/results:/rampgame/results" rampgame
# Not built on the project's CI machines (no Docker engine there): see README.md.
FROM ros:jazzy-ros-base

RUN apt-get update \
    && apt-get install -y --no-install-recommends \
       python3-pip python3-numpy python3-yaml python3-matplotlib python3-pytest python3-hypothesis \
       ros-jazzy-rosbag2-storage-mcap ros-jazzy-rosbag2-py ros-jazzy-visualization-msgs \
       tmux iproute2 \
    && rm -rf /var/lib/apt/lists/*

# SUMO, rosbags and the learning environment's PettingZoo at the versions pinned in requirements.lock
RUN pip3 install --no-cache-dir --break-system-packages \
       eclipse-sumo==1.28.0 libsumo==1.28.0 sumolib==1.28.0 traci==1.28.0 rosbags==0.11.9 \
       pettingzoo==1.27.0 gymnasium==1.3.0 farama-notifications==0.0.6

WORKDIR /rampgame
COPY . /rampgame
RUN rm -rf ros_ws/build ros_ws/install ros_ws/log .venv \
    && . /opt/ros/jazzy/setup.sh \
    && cd ros_ws \
    && COLCON_DEFAULTS_FILE=/rampgame/ros_ws/colcon_defaults.yaml colcon build

COPY docker/entrypoint.sh /entrypoint.sh
ENTRYPOINT ["/entrypoint.sh"]
CMD ["ros2", "run", "rampgame_bringup", "rampgame", "sweep", "--mode", "ros", "--out", "/rampgame/results"]
