#!/usr/bin/env bash
# Start the rampgame graph as separate processes and wait for the run to end:
#   sumo_bridge (which also computes the run's metrics), N x cav_fleet (partitioned by vehicle
#   id), and with --bag run_recorder (every topic into an MCAP bag, in lockstep with the bridge).
#   Every process gets its parameters from one ROS 2 parameter file.
# Uses `ros2 run` where the ROS 2 CLI exists, the installed executables otherwise.
# Ctrl-C (or any child failing) stops every child; exit code: the bridge's.
#
#   scripts/launch.sh --params graph_params.yaml --out DIR [--graph processes|composed] [--fleets N]
#                     [--bag PATH] [--markers] [--dashboard]
# --markers adds game_markers (/game_markers, recorded in the bag); --dashboard adds run_dashboard,
# whose live line goes to this script's standard error. --graph composed runs the same nodes in one
# process on one executor (composed_graph), still over DDS.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
params="" out="" graph=processes fleets=1 bag="" markers="" dashboard=""
while [ $# -gt 0 ]; do
  case "$1" in
    --params) params=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --graph) graph=$2; shift 2 ;;
    --fleets) fleets=$2; shift 2 ;;
    --bag) bag=$2; shift 2 ;;
    --markers) markers=1; shift ;;
    --dashboard) dashboard=1; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "launch.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$params" ] && [ -f "$params" ] || { echo "launch.sh: --params FILE is required" >&2; exit 2; }
[ -n "$out" ] || { echo "launch.sh: --out DIR is required" >&2; exit 2; }
[[ "$fleets" =~ ^[1-9][0-9]*$ ]] || { echo "launch.sh: --fleets must be a positive integer" >&2; exit 2; }
case "$graph" in processes|composed) ;; *) echo "launch.sh: --graph must be processes or composed" >&2; exit 2 ;; esac
mkdir -p "$out"

# shellcheck source=scripts/env.sh
source "$repo/scripts/env.sh"

if [ "$graph" = composed ]; then
  composed_args=(--fleets "$fleets")
  [ -n "$bag" ] && composed_args+=(--bag "$bag")
  [ -n "$markers" ] && composed_args+=(--markers)
  [ -n "$dashboard" ] && composed_args+=(--dashboard)
  # one process, in place of this script: its exit code is the script's, Ctrl-C reaches it directly;
  # its log goes where this script's goes (graph.log under rampgame run)
  rampgame_exec --replace rampgame_bringup composed_graph "${composed_args[@]}" --ros-args --params-file "$params"
fi

pids=()
start() { # start NAME PKG EXE [ARGS...]: one child, its output in $out/NAME.log
  local name=$1 pkg=$2 exe=$3
  shift 3
  ( rampgame_exec --replace "$pkg" "$exe" "$@" ) > "$out/$name.log" 2>&1 &
  pids+=("$!")
}
stop_all() {
  local pid
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap 'stop_all; exit 130' INT TERM

observers=0
if [ -n "$bag" ]; then
  start recorder rampgame_bringup run_recorder --ros-args --params-file "$params" -p "bag:=$bag"
  observers=1
fi
for ((i = 0; i < fleets; i++)); do
  start "fleet$i" rampgame_cav cav_fleet --ros-args --params-file "$params" -r "__node:=cav_fleet_$i" \
    -p "partition_index:=$i"
done
[ -n "$markers" ] && start markers rampgame_bringup game_markers --ros-args --params-file "$params"
if [ -n "$dashboard" ]; then
  ( rampgame_exec --replace rampgame_bringup run_dashboard --ros-args --params-file "$params" ) >"$out/dashboard.log" &
  pids+=("$!")
fi
start bridge sumo_bridge sumo_bridge --ros-args --params-file "$params" -p "observers:=$observers"
bridge_pid=${pids[-1]}

status=0
wait "$bridge_pid" || status=$?
# the others end by themselves when the run finishes; give them a bounded moment
for pid in "${pids[@]}"; do
  for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
done
stop_all
exit "$status"
