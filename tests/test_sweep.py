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
    # A wider top-ring gap lets more gas onto the second land and from there onto the third
    # (measured over these 4 cycles: 3.65 -> 4.36 bar and 2.93 -> 3.44 bar). Blow-by is not
    # asserted to rise: it passes ring 2, whose state (fluttering or seated, the reference is
    # bistable) decides it. Measured 1.12 -> 0.99 mg over 4 cycles, 1.13 -> 1.39 over 12,
    # and 0.95 at the 0.25 mm between them (flooded inlets; starved, the 0.20 mm gap gives
    # 0.28 % of the trapped mass over 4 cycles).
    assert large_results["land2_peak_bar"] > 1.1 * small_results["land2_peak_bar"]
    assert large_results["land3_peak_bar"] > 1.1 * small_results["land3_peak_bar"]
    assert 0.2 < small_results["blowby_percent_trapped"] < 2.0
    # The out-of-range gap is refused by the FMU; the other cases are unaffected.
    assert bad_results is None and "fmi2ExitInitializationMode" in bad_error
    path = sweep.write_csv(rows, list(grid), tmp_path / "sweep.csv")
    with path.open() as handle:
        table = list(csv.DictReader(handle))
    assert len(table) == 3
    assert float(table[1]["blowby_mg_per_cycle"]) == pytest.approx(large_results["blowby_mg_per_cycle"], rel=1e-5)
    assert table[2]["error"] and table[2]["blowby_mg_per_cycle"] == ""
