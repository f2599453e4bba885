"""The parameter sweep (examples/sweep.py) as a user runs it: full-factorial cases in
parallel processes, one refused case that does not stop the others, the CSV."""
import csv
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))

import sweep  # noqa: E402


def test_design_is_full_factorial_in_order():
    grid = sweep.parse_settings(["ring1.end_gap=1,2", "ring2.mass=3,4,5"])
    design = sweep.cases(grid)
    assert len(design) == 6
    assert design[0] == {"ring1.end_gap": 1.0, "ring2.mass": 3.0}
    assert design[-1] == {"ring1.end_gap": 2.0, "ring2.mass": 5.0}
    with pytest.raises(ValueError, match="NAME=V1"):
        sweep.parse_settings(["ring1.end_gap"])


def test_sweep_over_the_top_ring_gap(fmu_path, tmp_path):
    grid = {"ring1.end_gap": [0.20e-3, 0.30e-3, -1e-4]}
    rows = sweep.sweep(grid, cycles=4, fmu_path=fmu_path, workers=2, show_progress=False)
    (small, _, small_error), (large, large_results, large_error), (bad, bad_results, bad_error) = rows
    assert small == {"ring1.end_gap": 0.20e-3} and bad == {"ring1.end_gap": -1e-4}
    assert small_error is None and large_error is None
    small_results = rows[0][1]
    # A wider top-ring gap lets more gas onto the second land and through the pack
    # (measured over these 4 cycles: land 2 3.27 -> 4.59 bar, blow-by 1.39 -> 2.15 mg in
    # cycle 4). The third land's peak falls (2.07 -> 1.71 bar) and is not asserted: with
    # land 2 higher, ring 2 stays on its lower flank longer (8 groove crossings a cycle
    # against 10), and land 3, vented by the oil ring's deep gap, peaks lower though more
    # gas passes it (with the 0.3 mm gap depth and flooded inlets it rose, 2.93 -> 3.44 bar,
    # and blow-by fell, 1.12 -> 0.99 mg, with ring 2's state).
    assert large_results["land2_peak_bar"] > 1.1 * small_results["land2_peak_bar"]
    assert large_results["blowby_mg_per_cycle"] > 1.1 * small_results["blowby_mg_per_cycle"]
    assert large_results["land3_peak_bar"] < large_results["land2_peak_bar"]
    assert 0.2 < small_results["blowby_percent_trapped"] < 2.0
    # The out-of-range gap is refused by the FMU; the other cases are unaffected.
    assert bad_results is None and "fmi2ExitInitializationMode" in bad_error
    path = sweep.write_csv(rows, list(grid), tmp_path / "sweep.csv")
    with path.open() as handle:
        table = list(csv.DictReader(handle))
    assert len(table) == 3
    assert float(table[1]["blowby_mg_per_cycle"]) == pytest.approx(large_results["blowby_mg_per_cycle"], rel=1e-5)
    assert table[2]["error"] and table[2]["blowby_mg_per_cycle"] == ""
