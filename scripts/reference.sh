#!/usr/bin/env bash
# The main job, from a fresh clone: build RingPack.fmu, simulate the reference engine
# (SK-MDF300, 3600 rpm, full load) through fmpy, print the per-cycle summary and write
# the plots to examples/out/. Extra arguments go to examples/reference_run.py
# (e.g. --cycles 20).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
source scripts/python-env.sh
cargo run --quiet --release -p fmu-build
"$PYTHON" examples/reference_run.py "$@"
