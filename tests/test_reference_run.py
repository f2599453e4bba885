"""The reference run (examples/reference_run.py, the project's main job) on 4 cycles: what it
writes, and what the physics of a pack filling from crankcase pressure says about it.

The FMU is taken from $RINGPACK_FMU, else <repo>/target/fmu/RingPack.fmu (scripts/test.sh
builds it before running pytest). A missing FMU fails these tests: the run is what they
check, so without it nothing has been checked. Magnitudes (blow-by, pressures, friction)
are bracketed in tests/test_fmu_physics.py; here the relations between the cycles, the
lands and the rings that any sound ring-pack model shows.
"""
import os
import pathlib
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import reference_engine  # noqa: E402
import reference_run  # noqa: E402

FMU = pathlib.Path(os.environ.get("RINGPACK_FMU", ROOT / "target" / "fmu" / "RingPack.fmu"))
CYCLES = 4


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    if not FMU.is_file():
        pytest.fail(f"FMU not found: {FMU} (build it with `cargo run --release -p fmu-build`, "
                    "or point RINGPACK_FMU at one)", pytrace=False)
    out_dir = tmp_path_factory.mktemp("reference_run")
    return reference_run.run(cycles=CYCLES, fmu_path=FMU, out_dir=out_dir, verbose=False)


def cycle_rows(run, cycle):
    """The samples of `cycle` (1-based), both boundaries included, and their crank angle in
    degrees from the cycle's firing TDC."""
    start, end = run.boundary_index(cycle - 1), run.boundary_index(cycle)
    rows = run.result[start:end + 1]
    return rows, np.arange(rows.size) * run.step_degrees


def test_plots_written(run):
    assert sorted(path.name for path in run.plots) == sorted(reference_run.PLOT_NAMES)
    for path in run.plots:
        assert path.is_file() and path.stat().st_size > 10_000, path


def test_one_summary_row_per_cycle(run):
    assert [row.cycle for row in run.summary] == list(range(1, CYCLES + 1))
    assert run.result.size == CYCLES * run.samples_per_cycle + 1


def test_the_run_is_the_reference_operating_point(run):
    """The script gives the FMU the reference engine's speed and charge: the trapped mass the
    FMU reports is the one the single-zone engine model computes on its own (p V / (R T) at
    inlet valve closing), and the cylinder peak is its 74.0 bar at 7 deg after TDC."""
    for row in run.summary:
        assert row.trapped_mass == pytest.approx(reference_engine.trapped_mass(), rel=1e-9), row
        assert row.peak_cylinder_pressure == pytest.approx(74.0 * reference_run.BAR, rel=0.01), row
    rows, angle = cycle_rows(run, CYCLES)
    assert angle[np.argmax(rows["p_cyl"])] == pytest.approx(7.0, abs=1.0)


def test_the_pack_fills_over_the_first_cycles(run):
    """The pack starts at crankcase pressure, so the lands fill over the first cycles: the
    second-land peak and the blow-by rise from cycle 1 to cycle 2 and are settled from
    there (measured 2.99, 3.60, 3.60 bar and 1.13, 1.51, 1.51 mg: the oil ring's deep gap
    vents land 3, so the lands fill within a cycle; with the 0.3 mm gap depth they rose
    over three, 3.09, 4.00, 4.27 bar). The friction mean effective pressure falls from the
    first cycle on as the oil ring's film settles (0.371, 0.366, 0.355, 0.346 bar)."""
    land2 = [row.peak_land2_pressure for row in run.summary]
    blowby = [row.blowby_mass for row in run.summary]
    fmep = [row.friction_fmep for row in run.summary]
    assert land2[0] < 0.9 * land2[1] and abs(land2[2] / land2[1] - 1.0) < 0.01, land2
    assert blowby[0] < 0.9 * blowby[1] and abs(blowby[2] / blowby[1] - 1.0) < 0.02, blowby
    assert all(a > b for a, b in zip(fmep[1:], fmep[2:])), fmep


def test_the_lands_fill_in_series_behind_the_cylinder(run):
    """Gas reaches land 2 only through ring 1 and land 3 only through ring 2: each land is a
    volume behind an orifice, filled from the one above, so its pressure peaks lower and later
    than the one above (measured, cycle 4: cylinder 74.0 bar at 7 deg, land 2 4.29 bar at 22
    deg, land 3 3.25 bar at 50 deg), in every cycle."""
    for cycle in range(1, CYCLES + 1):
        rows, angle = cycle_rows(run, cycle)
        peaks = [rows[name].max() for name in ("p_cyl", "land2.p", "land3.p")]
        at = [angle[np.argmax(rows[name])] for name in ("p_cyl", "land2.p", "land3.p")]
        assert peaks[0] > peaks[1] > peaks[2] > reference_run.CRANKCASE_PRESSURE, (cycle, peaks)
        assert at[0] < at[1] < at[2] < 90.0, (cycle, at)


def test_the_crevice_returns_more_than_blows_by(run):
    """The top-land crevice and groove 1 fill to near cylinder pressure at firing and give
    most of that gas back to the cylinder in the expansion stroke; what passes ring 1's gap
    and goes on past rings 2 and 3 is a small part of it (MODEL.md 2.4: the crevice return
    is about ten times the blow-by; measured 21, 12, 11 and 13 times in cycles 1-4)."""
    for row in run.summary:
        assert row.crevice_return_mass > 5.0 * row.blowby_mass, row
        assert row.blowback_mass > 0.0, row


def test_the_top_ring_rubs_hardest_at_firing(run):
    """Ring 1's friction peaks at the cylinder pressure peak (measured at 7-9 deg after firing
    TDC): the gas behind it presses it onto the liner hardest there, while the piston is
    nearly still and the oil film, with no wedge to build it, is at its thinnest."""
    for cycle in range(1, CYCLES + 1):
        rows, angle = cycle_rows(run, cycle)
        at = angle[np.argmax(np.abs(rows["ring1.F_friction"]))]
        assert at <= 20.0 or at >= 700.0, (cycle, at)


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
