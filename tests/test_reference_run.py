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


def test_friction_summary(run):
    """Ring-pack FMEP (friction.fmep, read with the other per-cycle outputs) and the peak
    top-ring friction force of every cycle: some tenths of a bar and tens of newtons
    (see tests/test_fmu_physics.py for the sources)."""
    for row in run.summary:
        assert row.friction_fmep == run.result["friction.fmep"][row.readout_sample]
        assert 0.1 * reference_run.BAR <= row.friction_fmep <= 0.8 * reference_run.BAR, row
        start, end = run.boundary_index(row.cycle - 1), run.boundary_index(row.cycle)
        peak = np.abs(run.result["ring1.F_friction"][start:end + 1]).max()
        assert row.peak_top_ring_friction == peak
        assert 5.0 <= row.peak_top_ring_friction <= 60.0, row


def test_summary_prints_friction(run, capsys):
    reference_run.print_summary(run)
    lines = capsys.readouterr().out.splitlines()
    header = next(line for line in lines if line.startswith("cycle"))
    assert header.split()[-3:] == ["FMEP", "F1", "max"]
    rows = [line.split() for line in lines if line.split() and line.split()[0] in {"1", "2", "3", "4"}]
    assert len(rows) == CYCLES
    for row, summary in zip(rows, run.summary):
        assert float(row[-2]) == pytest.approx(summary.friction_fmep / reference_run.BAR, abs=1e-4)
        assert float(row[-1]) == pytest.approx(summary.peak_top_ring_friction, abs=0.01)
    assert any(line.startswith("ring-pack friction, cycle 4: FMEP") for line in lines)


def test_missing_fmu_exits_non_zero(tmp_path, capsys):
    assert reference_run.main(["--fmu", str(tmp_path / "missing.fmu"), "--out", str(tmp_path)]) != 0
    assert "FMU not found" in capsys.readouterr().err
