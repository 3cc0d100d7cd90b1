#!/usr/bin/env bash
# Set up dem-calib on a Debian machine: LIGGGHTS from Debian, a virtual environment in
# .venv with the package and its test extras. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
need=()
command -v liggghts >/dev/null || need+=(liggghts)
python3 -c "import ensurepip, venv" 2>/dev/null || need+=(python3-venv)
if [ ${#need[@]} -gt 0 ]; then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}" >/dev/null
fi
[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip >/dev/null
.venv/bin/python -m pip install -q -e '.[test]'
echo "setup done: $(liggghts -h | grep -m1 -o 'LIGGGHTS-PUBLIC [0-9.]*'), $(.venv/bin/dem-calib --version)"
