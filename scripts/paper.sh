#!/usr/bin/env bash
# The paper study (Hernandez-Comas et al., Lubricants 2021, 9, 25), from a fresh clone:
# build RingPack.fmu, run the reference case and the six modifications of the paper's
# Table 1 on the calibrated ring data (examples/paper/calibrated.json) until periodic, and
# write examples/paper/{results.json,table.csv,table.md,REPORT.md,figures/}.
# `scripts/paper.sh --calibrate` first re-fits the calibration (a few minutes).
# Other arguments go to examples/paper/study.py (e.g. --max-cycles 40).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
source scripts/python-env.sh
cargo run --quiet --release -p fmu-build
if [ "${1:-}" = "--calibrate" ]; then
    shift
    "$PYTHON" examples/paper/calibrate.py
fi
"$PYTHON" examples/paper/study.py "$@"
