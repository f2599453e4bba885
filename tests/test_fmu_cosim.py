"""RingPack.fmu in the Open Simulation Platform's libcosim (through libcosimpy) against fmpy.

libcosim keeps time in integer nanoseconds and hands the FMU
currentCommunicationPoint = t_k / 1e9 and communicationStepSize = t_(k+1) / 1e9 - t_k / 1e9
(cosim::to_double_duration). The fmpy run below does exactly that, with the same p_cyl values
(zero-order hold, no input derivatives), so both run the same floating-point operations in
the same binary and must agree exactly.
"""
import subprocess

import numpy as np
import pytest

import helpers_fmu as h
from helpers_fmu import VR, BAR

STEP_NS = int(h.STEP_1DEG * 1e9)        # 46296 ns, the 1-degree step truncated to whole ns
CYCLES = 5
STEPS = int(round(CYCLES * h.FOUR_PI / h.OMEGA * 1e9 / STEP_NS))
RECORDED = ["theta", "land2.p", "land3.p", "groove1.p", "ring1.z", "blowby.mass", "blowby.per_cycle",
            "ring2.flutter", "cylinder.outflow_mass", "pack.stored_mass", "p_cyl"]
RECORDED_VRS = [VR[name] for name in RECORDED]


@pytest.fixture(scope="module")
def libcosim():
    """libcosimpy with its shared library loaded; a clear failure (with ldd) if it cannot load."""
    try:
        from libcosimpy._internal import libcosimc
        library = libcosimc()
    except Exception as error:  # noqa: BLE001 - reported in full below
        import glob
        import importlib.util
        import os
        spec = importlib.util.find_spec("libcosimpy")
        details = [f"libcosimpy package: {spec.origin if spec else 'not installed'}"]
        if spec is not None:
            pattern = os.path.join(os.path.dirname(spec.origin), "libcosimc", "*.so*")
            for path in glob.glob(pattern):
                ldd = subprocess.run(["ldd", path], capture_output=True, text=True)
                details.append(f"ldd {path}:\n{ldd.stdout}{ldd.stderr}")
        pytest.fail(f"libcosimpy's libcosimc cannot be loaded: {error!r}\n" + "\n".join(details), pytrace=False)
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    log_output_level(CosimLogLevel.ERROR)
    return library


def time_points(count):
    """Double time points t_k = (k * step_ns) / 1e9 exactly as libcosim converts them."""
    return [(k * STEP_NS) / 1e9 for k in range(count + 1)]


@pytest.fixture(scope="module")
def cylinder_pressure():
    times = np.array(time_points(STEPS))
    return [float(p) for p in h.reference_engine.cylinder_pressure(np.degrees(h.OMEGA * times))]


@pytest.fixture(scope="module")
def libcosim_run(libcosim, fmu, cylinder_pressure):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    execution = CosimExecution.from_step_size(STEP_NS)
    slave = CosimLocalSlave(fmu_path=str(fmu.path), instance_name="ringpack")
    index = execution.add_local_slave(slave)
    assert index == 0
    manipulator = CosimManipulator.create_override()
    assert execution.add_manipulator(manipulator)
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer)
    rows = []
    for k in range(STEPS):
        assert manipulator.slave_real_values(index, [VR["p_cyl"]], [cylinder_pressure[k]])
        assert execution.step(), f"libcosim step {k} failed: {execution.status()}"
        rows.append(observer.last_real_values(index, RECORDED_VRS))
    status = execution.status()
    variables = {v.name.decode(): (v.reference, v.causality) for v in execution.slave_variables(index)}
    return {"values": np.array(rows), "current_time": status.current_time, "variables": variables,
            "execution": execution, "slave": slave, "manipulator": manipulator, "observer": observer}


@pytest.fixture(scope="module")
def fmpy_run(fmu, cylinder_pressure):
    times = time_points(STEPS)
    slave = h.initialized_slave(fmu)
    try:
        rows = []
        for k in range(STEPS):
            slave.setReal([VR["p_cyl"]], [cylinder_pressure[k]])
            slave.doStep(times[k], times[k + 1] - times[k])
            rows.append(slave.getReal(RECORDED_VRS))
    finally:
        h.dispose(slave)
    return np.array(rows)


def test_libcosim_reached_the_end_time(libcosim_run):
    assert libcosim_run["current_time"] == STEPS * STEP_NS
    assert libcosim_run["values"].shape == (STEPS, len(RECORDED))


def test_libcosim_sees_the_model_description(libcosim_run):
    from libcosimpy.CosimEnums import CosimVariableCausality

    causality = {"input": CosimVariableCausality.INPUT.value, "output": CosimVariableCausality.OUTPUT.value,
                 "parameter": CosimVariableCausality.PARAMETER.value}
    variables = libcosim_run["variables"]
    assert set(variables) == set(h.VARIABLES)
    for name, variable in h.VARIABLES.items():
        assert variables[name] == (variable.vr, causality[variable.causality]), name


def test_libcosim_and_fmpy_agree_exactly(libcosim_run, fmpy_run):
    cosim = libcosim_run["values"]
    assert cosim.shape == fmpy_run.shape
    # p_cyl read back: both were given the same input values.
    assert np.array_equal(cosim[:, RECORDED.index("p_cyl")], fmpy_run[:, RECORDED.index("p_cyl")])
    scale = np.maximum(np.abs(fmpy_run).max(axis=0), 1e-300)
    relative = np.abs(cosim - fmpy_run) / scale
    worst = {name: float(relative[:, i].max()) for i, name in enumerate(RECORDED)}
    print(f"libcosim vs fmpy, {STEPS} steps of {STEP_NS} ns: max relative difference per output {worst}")
    assert max(worst.values()) < 1e-6, worst
    # Same binary, same inputs, same doubles for time and step: bit-identical.
    assert max(worst.values()) == 0.0, worst


def test_libcosim_run_is_physical(libcosim_run):
    values = libcosim_run["values"]
    column = {name: values[:, i] for i, name in enumerate(RECORDED)}
    p_cyl_peak = column["p_cyl"].max()
    assert p_cyl_peak == pytest.approx(74.0 * BAR, rel=0.01)
    # The second land peaks between a few and 40 % of the cylinder's (ours 4.9 %, below the
    # literature's 10-40 %: README).
    assert 0.03 * p_cyl_peak <= column["land2.p"].max() <= 0.40 * p_cyl_peak
    assert column["land3.p"].max() < column["land2.p"].max()
    per_cycle = column["blowby.per_cycle"][-1]
    assert 1.0e-6 < per_cycle < 3.0e-6
    # Read as a Real like every other output: a whole number, and ring 2 flutters.
    flutter = column["ring2.flutter"]
    print(f"ring2.flutter through libcosim, the values read: {sorted(set(flutter.tolist()))}")
    assert np.all(flutter == np.round(flutter)) and flutter[-1] > 4.0, flutter[-1]
    imbalance = np.diff(column["cylinder.outflow_mass"] - column["blowby.mass"] - column["pack.stored_mass"])
    assert np.abs(imbalance).max() <= 1e-9 * column["pack.stored_mass"].max()
