#!/usr/bin/env bash
# Run franka-sim on 127.0.0.1 (robot 1337, gripper 1338) with the offline FR3 model of
# setup.sh. Extra arguments go to franka-sim's server (see `serve.sh --help`). Headless.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
home="${RGC_FRANKA_SIM_HOME:-$HOME/.cache/rgc/franka-sim}"
"$here/setup.sh" >/dev/null
export FR3_MJCF="$home/fr3.xml"
export MUJOCO_GL="${MUJOCO_GL:-egl}"
exec "$home/venv/bin/run-franka-sim-server" "$@"
