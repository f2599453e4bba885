#!/usr/bin/env bash
# The whole test suite, from a fresh clone: the FMU build, Rust unit and integration
# tests (one of them imports the built FMU), then the fmpy- and libcosimpy-driven tests.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
source scripts/python-env.sh
# The fmi crate (dev-dependency, tests/imported_fmu.rs) runs bindgen in its build: libclang.
if ! dpkg -s libclang-dev >/dev/null 2>&1; then
    if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
    echo "== installing libclang-dev"
    apt_install() { ${SUDO:-} env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends libclang-dev; }
    apt_install || { ${SUDO:-} apt-get update && apt_install; }
fi
# Before the Rust tests: tests/imported_fmu.rs loads the built FMU.
echo "== building target/fmu/RingPack.fmu"
cargo run --quiet --release -p fmu-build
echo "== Rust tests"
if cargo nextest --version >/dev/null 2>&1; then
    cargo nextest run --workspace --no-fail-fast
else
    cargo test --workspace --no-fail-fast
fi
cargo test --doc --workspace
echo "== FMU tests (fmpy, libcosimpy)"
"$PYTHON" -m pytest -q tests
