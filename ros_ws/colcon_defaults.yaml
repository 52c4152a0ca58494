# colcon defaults for this workspace (scripts/bootstrap.sh points COLCON_DEFAULTS_FILE here).
# Paths are relative to ros_ws/, where colcon runs.
build:
  base-paths: ["../src"]
  cmake-args:
    - "-DCMAKE_PROJECT_INCLUDE=../../ros_ws/cmake/prune_missing_include_dirs.cmake"
    - "-DBUILD_TESTING=OFF"
    - "-DPython3_FIND_VIRTUALENV=ONLY"
test:
  base-paths: ["../src"]  # colcon test runs each package's src/<pkg>/test with pytest
