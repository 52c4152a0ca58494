# Source this file (bash) to use the bootstrapped workspace: the venv's tools on PATH and
# ros_ws/install sourced, so that `import rclpy, libsumo, rampgame_msgs` and the installed
# executables work, from any folder (`rampgame ...` is on PATH). scripts/bootstrap.sh must have run
# first. The repository is resolved to an absolute path here, once: sourcing by a relative path and
# then changing folders works.
_rampgame_repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export RAMPGAME_REPO="$_rampgame_repo"
export VIRTUAL_ENV="$_rampgame_repo/.venv"
export PATH="$_rampgame_repo/ros_ws/install/rampgame_bringup/lib/rampgame_bringup:$VIRTUAL_ENV/bin:$PATH"
export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
# the ROS setup scripts read unset variables; relax nounset while sourcing them
case $- in *u*) _rampgame_nounset=1; set +u ;; *) _rampgame_nounset= ;; esac
# shellcheck disable=SC1091
source "$_rampgame_repo/ros_ws/install/setup.bash"
[ -n "$_rampgame_nounset" ] && set -u
unset _rampgame_repo _rampgame_nounset

# rampgame_exec [--replace] PKG EXE [ARGS...]: run an installed executable of the workspace, the way
# `ros2 run PKG EXE` does. Where the ROS 2 CLI exists (the Docker image) it is `ros2 run`;
# elsewhere (PyPI wheels, no CLI) the same executable from ros_ws/install. It runs as a child, so
# an interactive shell that calls it stays open; --replace execs it instead (scripts, so that a
# signal to the script's process reaches the executable).
rampgame_exec() {
  local how=""
  if [ "${1:-}" = "--replace" ]; then how=exec; shift; fi
  local pkg=$1 exe=$2
  shift 2
  if command -v ros2 >/dev/null 2>&1; then
    $how ros2 run "$pkg" "$exe" "$@"
    return
  fi
  local prefix="$RAMPGAME_REPO/ros_ws/install/$pkg/lib/$pkg"
  [ -x "$prefix/$exe" ] || { echo "rampgame_exec: no executable $exe in package $pkg ($prefix)" >&2; return 127; }
  $how "$prefix/$exe" "$@"
}
