"""Checks of the reference run script (examples/reference_run.py) on a 4-cycle run.

The FMU is taken from $RINGPACK_FMU, else <repo>/target/fmu/RingPack.fmu
(scripts/test.sh builds it before running pytest).
"""
import os
import pathlib
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import reference_run  # noqa: E402

FMU = pathlib.Path(os.environ.get("RINGPACK_FMU", ROOT / "target" / "fmu" / "RingPack.fmu"))
CYCLES = 4


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    if not FMU.is_file():
        pytest.skip(f"FMU not found: {FMU} (build it with `cargo run --release -p fmu-build`)")
    out_dir = tmp_path_factory.mktemp("reference_run")
    return reference_run.run(cycles=CYCLES, fmu_path=FMU, out_dir=out_dir, verbose=False)


def test_plots_written(run):
    assert sorted(path.name for path in run.plots) == sorted(reference_run.PLOT_NAMES)
    for path in run.plots:
        assert path.is_file() and path.stat().st_size > 10_000, path


def test_one_summary_row_per_cycle(run):
    assert [row.cycle for row in run.summary] == list(range(1, CYCLES + 1))
    assert run.result.size == CYCLES * run.samples_per_cycle + 1


def test_per_cycle_blowby_matches_cumulative_mass(run):
    mass = run.result["blowby.mass"]
    boundaries = mass[[run.boundary_index(cycle) for cycle in range(CYCLES + 1)]]
    per_cycle = np.array([row.blowby_mass for row in run.summary])
    np.testing.assert_allclose(per_cycle, np.diff(boundaries), rtol=1e-9, atol=0.0)


def test_blowby_fraction_of_trapped_mass(run):
    fourth = run.summary[3]
    assert 0.003 <= fourth.blowby_fraction <= 0.02
    assert fourth.blowby_fraction == pytest.approx(fourth.blowby_mass / fourth.trapped_mass, rel=1e-9)


def test_peak_land2_pressure_relative_to_cylinder(run):
    fourth = run.summary[3]
    assert 0.05 <= fourth.peak_land2_pressure / fourth.peak_cylinder_pressure <= 0.40


def test_missing_fmu_exits_non_zero(tmp_path, capsys):
    assert reference_run.main(["--fmu", str(tmp_path / "missing.fmu"), "--out", str(tmp_path)]) != 0
    assert "FMU not found" in capsys.readouterr().err
