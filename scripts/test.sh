#!/usr/bin/env bash
# The whole test suite, from a fresh clone: Rust unit and integration tests, the FMU
# build, then the fmpy- and libcosimpy-driven tests of the built FMU.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
source scripts/python-env.sh
echo "== Rust tests"
if cargo nextest --version >/dev/null 2>&1; then
    cargo nextest run --workspace --no-fail-fast
else
    cargo test --workspace --no-fail-fast
fi
cargo test --doc --workspace
echo "== building target/fmu/RingPack.fmu"
cargo run --quiet --release -p fmu-build
echo "== FMU tests (fmpy, libcosimpy)"
"$PYTHON" -m pytest -q tests
