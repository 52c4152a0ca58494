# rampgame on a stock ROS 2 Jazzy image: ROS from the distribution's apt packages, SUMO from
# PyPI, the workspace built with colcon, the graph run with `ros2 run`.
# Build from the repository root:   docker build -f docker/Dockerfile -t rampgame .
# Run the main job:                 docker run --rm -v "$PWD/results:/rampgame/results" rampgame
# Not built on the project's CI machines (no Docker engine there): see README.md.
FROM ros:jazzy-ros-base

RUN apt-get update \
    && apt-get install -y --no-install-recommends \
       python3-pip \
       ros-jazzy-rosbag2-storage-mcap ros-jazzy-rosbag2-py ros-jazzy-visualization-msgs \
       tmux iproute2 \
    && rm -rf /var/lib/apt/lists/*

# every other Python package at the version requirements.lock pins (SUMO, numpy, rosbags, matplotlib, SALib, Dask,
# PettingZoo, the test tools): the lock less what the ROS image has from apt (docker/image_requirements.py)
COPY requirements.lock docker/image_requirements.py /tmp/rampgame/
RUN python3 /tmp/rampgame/image_requirements.py /tmp/rampgame/requirements.lock > /tmp/rampgame/image.txt \
    && pip3 install --no-cache-dir --break-system-packages --no-deps -r /tmp/rampgame/image.txt

WORKDIR /rampgame
COPY . /rampgame
# the per-step kernels compiled into numba's cache in the image: no run's start-up pays it
RUN rm -rf ros_ws/build ros_ws/install ros_ws/log .venv \
    && . /opt/ros/jazzy/setup.sh \
    && cd ros_ws \
    && COLCON_DEFAULTS_FILE=/rampgame/ros_ws/colcon_defaults.yaml colcon build \
    && . install/setup.sh \
    && python3 -m rampgame_run.compiled

COPY docker/entrypoint.sh /entrypoint.sh
ENTRYPOINT ["/entrypoint.sh"]
CMD ["ros2", "run", "rampgame_bringup", "rampgame", "sweep", "--mode", "ros", "--out", "/rampgame/results"]
