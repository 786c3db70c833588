#!/bin/sh
# Regenerates every committed file of Data/ (deterministic: fixed seeds, fixed parameters).
# Needs Debian's gmsh Python API: /usr/bin/python3 (not a virtualenv python without gmsh).
set -e
cd "$(dirname "$0")"
PY=/usr/bin/python3
for script in make_tiny_box.py make_fig1_face.py make_gear_half.py make_propeller.py make_toy_block.py; do
  if [ -f "$script" ]; then
    echo "== $script"
    "$PY" "$script"
  fi
done
