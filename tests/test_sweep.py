"""The sweep tool (examples/sweep.py) as a user runs it: designs (full factorial, Latin
hypercube, Sobol, a CSV of cases), operating levels (speed, load) beside the FMU's
parameters, a Dask LocalCluster that gives a serial run's file bit for bit, a run killed
half-way and resumed that writes an unbroken run's file, and refused cases with the FMU's
reason."""
import csv
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))

import sweep  # noqa: E402

# Short runs: these tests are about the tool, not about settling.
QUICK = sweep.Settings(max_cycles=2, min_cycles=2)


def read(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def test_a_full_factorial_varies_the_first_name_slowest():
    cases = sweep.design("factorial", {"ring1.end_gap": "1e-4,2e-4", "ring2.mass": "3,4,5"}, {"load": "0.9"})
    assert len(cases) == 6
    assert cases[0] == {"ring1.end_gap": 1e-4, "ring2.mass": 3.0, "load": 0.9}
    assert cases[-1] == {"ring1.end_gap": 2e-4, "ring2.mass": 5.0, "load": 0.9}
    with pytest.raises(sweep.SweepError, match="NAME="):
        sweep.parse_assignments(["ring1.end_gap"], "--vary")
    with pytest.raises(sweep.SweepError, match="both varied and fixed"):
        sweep.design("factorial", {"load": "1,2"}, {"load": "3"})


def test_a_latin_hypercube_puts_one_case_in_every_stratum_of_every_range():
    ranges = {"ring1.end_gap": "0.2e-3:0.3e-3", "speed_rpm": "2000:4000"}
    cases = sweep.design("lhs", ranges, {}, samples=20, seed=3)
    assert cases == sweep.design("lhs", ranges, {}, samples=20, seed=3), "seeded: the same design again"
    assert cases != sweep.design("lhs", ranges, {}, samples=20, seed=4)
    for name, (low, high) in {"ring1.end_gap": (0.2e-3, 0.3e-3), "speed_rpm": (2000.0, 4000.0)}.items():
        strata = sorted(int((case[name] - low) / (high - low) * 20) for case in cases)
        assert strata == list(range(20)), (name, strata)
    with pytest.raises(sweep.SweepError, match="LOW:HIGH"):
        sweep.design("lhs", {"load": "0.5,1"}, {}, samples=4)


def test_a_sobol_design_takes_a_power_of_two_and_stays_in_range():
    cases = sweep.design("sobol", {"load": "0.5:1.0", "ring2.mass": "0.008:0.012"}, {}, samples=16, seed=1)
    assert len(cases) == 16 and len({case["load"] for case in cases}) == 16
    assert all(0.5 <= case["load"] <= 1.0 and 0.008 <= case["ring2.mass"] <= 0.012 for case in cases)
    # Balanced: each half of each range holds half of the points.
    assert sum(case["load"] < 0.75 for case in cases) == 8
    with pytest.raises(sweep.SweepError, match="power of 2"):
        sweep.design("sobol", {"load": "0.5:1.0"}, {}, samples=20)


def test_cases_come_from_a_csv_and_unknown_names_are_refused(fmu_path, tmp_path):
    path = tmp_path / "cases.csv"
    path.write_text("ring1.end_gap,speed_rpm\n0.2e-3,3000\n\n0.3e-3,3600\n")
    assert sweep.design("csv", {}, {}, cases_path=path) == [{"ring1.end_gap": 0.2e-3, "speed_rpm": 3000.0},
                                                              {"ring1.end_gap": 0.3e-3, "speed_rpm": 3600.0}]
    path.write_text("ring1.end_gap,speed_rpm\n0.2e-3\n")
    with pytest.raises(sweep.SweepError, match="line 2: 1 values for 2 columns"):
        sweep.design("csv", {}, {}, cases_path=path)
    with pytest.raises(sweep.SweepError, match="no parameter named 'ring9.mass'.*speed_rpm"):
        sweep.sweep([{"ring9.mass": 1.0}], fmu_path, tmp_path / "out.csv", QUICK, serial=True, progress=False)


def test_speed_and_load_are_levels_a_case_sets(fmu_path, tmp_path):
    cases = sweep.design("factorial", {"speed_rpm": "2000,3600", "load": "0.6,1.0"}, {})
    settings = sweep.Settings(max_cycles=4, min_cycles=4)
    sweep.sweep(cases, fmu_path, tmp_path / "levels.csv", settings, workers=2, progress=False)
    rows = {(float(r["speed_rpm"]), float(r["load"])): r for r in read(tmp_path / "levels.csv")}
    blowby = {key: float(row["blowby_mg_per_cycle"]) for key, row in rows.items()}
    assert all(row["status"] == "ok" and row["cycles"] == "4" for row in rows.values())
    # The rings leak for longer each cycle at a lower speed: blow-by per cycle grows about
    # with the cycle's duration, 1.8 times at 2000 against 3600 rpm (measured 2.07 at full
    # load, the lands filling higher in the longer cycle).
    assert blowby[(2000.0, 1.0)] > 1.5 * blowby[(3600.0, 1.0)]
    assert blowby[(2000.0, 0.6)] > 1.5 * blowby[(3600.0, 0.6)]
    # A higher cylinder pressure pushes more gas past the rings (measured 1.61 times at
    # 3600 rpm from load 0.6 to 1).
    assert blowby[(3600.0, 1.0)] > 1.3 * blowby[(3600.0, 0.6)]
    assert float(rows[(3600.0, 1.0)]["land2_peak_bar"]) > float(rows[(3600.0, 0.6)]["land2_peak_bar"])


def extractions():
    """The FMU extractions of sweeps under the temporary directory (Dask's scratch space is
    there too)."""
    return sorted(str(path) for path in pathlib.Path(tempfile.gettempdir()).rglob("ringpack-fmu-*"))


def test_an_lhs_on_a_local_cluster_equals_a_serial_run_bit_for_bit(fmu_path, tmp_path):
    cases = sweep.design("lhs", {"ring1.end_gap": "0.15e-3:0.35e-3", "ring2.mass": "0.008:0.012",
                                 "speed_rpm": "2500:4000", "load": "0.7:1.0"}, {}, samples=20, seed=7)
    before = extractions()
    serial = sweep.sweep(cases, fmu_path, tmp_path / "serial.csv", QUICK, serial=True, progress=False)
    cluster = sweep.sweep(cases, fmu_path, tmp_path / "cluster.csv", QUICK, workers=2, progress=False)
    # Each run's extractions (one in this process, one per worker) are gone with it.
    assert extractions() == before
    assert cluster == serial
    assert (tmp_path / "cluster.csv").read_bytes() == (tmp_path / "serial.csv").read_bytes()
    rows = read(tmp_path / "serial.csv")
    assert [int(r["case"]) for r in rows] == list(range(20))
    assert all(r["status"] == "ok" for r in rows)
    assert len({r["blowby_mg_per_cycle"] for r in rows}) == 20, "every case its own result"
    # Each written number reads back as the case's own value, bit for bit.
    assert all(float(r["ring1.end_gap"]) == case["ring1.end_gap"] for r, case in zip(rows, cases))


def test_a_sobol_design_runs_on_a_local_cluster(fmu_path, tmp_path):
    cases = sweep.design("sobol", {"ring2.end_gap": "0.3e-3:0.5e-3", "p_crankcase": "0.9e5:1.2e5"}, {},
                         samples=8, seed=2)
    rows = sweep.sweep(cases, fmu_path, tmp_path / "sobol.csv", QUICK, workers=2, progress=False)
    table = read(tmp_path / "sobol.csv")
    assert len(rows) == 8 and all(r["status"] == "ok" for r in table)
    assert [float(r["p_crankcase"]) for r in table] == [case["p_crankcase"] for case in cases]
    assert len({r["blowby_mg_per_cycle"] for r in table}) == 8


def test_a_killed_sweep_resumed_writes_the_same_file_as_an_unbroken_one(fmu_path, tmp_path):
    command = [sys.executable, str(ROOT / "examples" / "sweep.py"), "--design", "lhs", "--samples", "12",
               "--seed", "5", "--vary", "ring1.end_gap=0.15e-3:0.35e-3", "--vary", "load=0.7:1.0",
               "--max-cycles", "2", "--min-cycles", "2", "--serial", "--no-progress", "--fmu", str(fmu_path)]
    unbroken, broken = tmp_path / "unbroken.csv", tmp_path / "broken.csv"
    subprocess.run(command + ["--out", str(unbroken)], check=True, capture_output=True)
    process = subprocess.Popen(command + ["--out", str(broken)], stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None:
        if broken.exists() and len(broken.read_text().splitlines()) >= 5:  # the header and 4 cases
            break
        time.sleep(0.01)
    assert process.poll() is None, "the sweep ended before it could be killed"
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    kept = len(read(broken))
    assert 4 <= kept < 12, kept
    assert broken.read_bytes() != unbroken.read_bytes()
    resumed = subprocess.run(command + ["--out", str(broken), "--resume"], capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    assert broken.read_bytes() == unbroken.read_bytes()


def test_resume_keeps_finished_rows_runs_the_rest_and_refuses_another_designs_file(fmu_path, tmp_path):
    cases = sweep.design("factorial", {"ring1.end_gap": "0.2e-3,0.25e-3,0.3e-3"}, {})
    out = tmp_path / "sweep.csv"
    sweep.sweep(cases, fmu_path, out, QUICK, serial=True, progress=False)
    original = read(out)
    lines = out.read_text().splitlines()
    # Case 1's row marked (a finished row is kept verbatim, not run again), case 2's dropped,
    # and a half-written line as a crash leaves it.
    lines[2] = lines[2].replace(original[1]["blowby_mg_per_cycle"], "42.0")
    out.write_text("\n".join(lines[:3]) + "\n2,0.0003,o")
    sweep.sweep(cases, fmu_path, out, QUICK, resume=True, serial=True, progress=False)
    resumed = read(out)
    assert resumed[1]["blowby_mg_per_cycle"] == "42.0"
    assert resumed[0] == original[0] and resumed[2] == original[2]
    other = sweep.design("factorial", {"ring1.end_gap": "0.2e-3,0.26e-3,0.3e-3"}, {})
    with pytest.raises(sweep.SweepError, match="case 1 has ring1.end_gap = 0.00025.*another design"):
        sweep.sweep(other, fmu_path, out, QUICK, resume=True, serial=True, progress=False)
    with pytest.raises(sweep.SweepError, match="columns"):
        sweep.sweep([{"ring2.mass": 0.01}], fmu_path, out, QUICK, resume=True, serial=True, progress=False)


def test_a_refused_case_records_the_fmus_reason_and_the_others_run(fmu_path, tmp_path):
    cases = sweep.design("factorial", {"ring1.end_gap": "0.2e-3,-1e-4", "speed_rpm": "3600,0"}, {})
    sweep.sweep(cases, fmu_path, tmp_path / "sweep.csv", QUICK, workers=2, progress=False)
    rows = read(tmp_path / "sweep.csv")
    assert [r["status"] for r in rows] == ["ok", "refused", "refused", "refused"]
    assert rows[0]["reason"] == "" and float(rows[0]["blowby_mg_per_cycle"]) > 0
    # The FMU's own message, naming the parameter and its range, then the call it refused.
    assert "ring1.end_gap = -1e-4 is outside its allowed range" in rows[2]["reason"]
    assert "fmi2ExitInitializationMode" in rows[2]["reason"]
    assert all(r["blowby_mg_per_cycle"] == "" for r in rows[1:])
    assert "speed_rpm" in rows[1]["reason"] or "omega" in rows[1]["reason"]


def test_a_serial_sweep_leaves_no_freed_logger_behind(fmu_path, tmp_path):
    # Regression: fmpy's logger proxy keeps one logger for the whole process, the last one
    # registered. A serial case registered its own and let it be freed, so the next message
    # of any instance made with fmpy's default callbacks (here a refused fmi2DoStep) called
    # freed memory and killed the process with a segmentation fault.
    import math

    import reference_run
    from fmpy.fmi1 import FMICallException

    sweep.sweep([{"load": 0.8}], fmu_path, tmp_path / "one.csv", QUICK, serial=True, progress=False)
    slave, references = reference_run.open_slave(fmu_path, instance_name="after_sweep")
    step = math.radians(1.0) / reference_run.CRANK_SPEED
    try:
        slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=step)
        with pytest.raises(FMICallException):
            slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=step)  # logs its refusal
    finally:
        slave.freeInstance()
    assert read(tmp_path / "one.csv")[0]["status"] == "ok"
