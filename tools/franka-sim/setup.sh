#!/usr/bin/env bash
# The test cell's robot: franka-sim (a server that speaks the libfranka network protocol, on
# MuJoCo) in its own virtual environment, since it pins numpy 1.26 and mujoco < 3.3, which
# rgc's environment cannot share. Idempotent and cached: a second run only checks.
#
#   tools/franka-sim/setup.sh            # creates $RGC_FRANKA_SIM_HOME (default ~/.cache/rgc/franka-sim)
#   tools/franka-sim/serve.sh [ARGS...]  # runs the server on 127.0.0.1:1337 (gripper: 1338)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
home="${RGC_FRANKA_SIM_HOME:-$HOME/.cache/rgc/franka-sim}"
version="1.1.7"
python="${PYTHON:-python3}"

ready() {
  [[ -x "$home/venv/bin/python" ]] && "$home/venv/bin/python" -c \
    "import importlib.metadata as m, sys; sys.exit(m.version('franka-sim') != '$version')" 2>/dev/null
}
if ! ready; then
  mkdir -p "$home"
  rm -rf "$home/venv"
  "$python" -m venv "$home/venv"
  "$home/venv/bin/python" -m pip install --quiet --upgrade pip
  "$home/venv/bin/python" -m pip install --quiet "franka-sim==$version"
fi
# the FR3 model, offline (franka-sim would fetch one from the network), rebuilt when its
# generator changes
if [[ ! -f "$home/fr3.xml" || "$here/fr3_mjcf.py" -nt "$home/fr3.xml" ]]; then
  "$home/venv/bin/python" "$here/fr3_mjcf.py" "$home/fr3.xml"
fi
echo "franka-sim $version ready in $home"
