"""The examples' fast path through the C functions (examples/reference_run.py: Stepper,
extracted), against fmpy's own FMU2Slave methods.

- A Stepper run gives the outputs fmpy's setReal / setRealInputDerivatives / doStep /
  getReal give, bit for bit, with the inputs held and with their derivatives.
- A status above fmi2Warning raises fmpy's FMICallException naming the function, and the
  instance goes on.
- The FMU is extracted once per process, so that every instance loads the same library
  (and finds the film tables an earlier one built).
"""
import math
import pathlib
import sys

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import reference_run  # noqa: E402

OUTPUTS = ("land2.p", "land3.p", "ring1.lift", "ring2.twist", "blowby.mass", "ring1.F_friction")
STEPS = 180


@pytest.fixture(scope="module")
def pressures():
    angles = np.arange(STEPS + 1, dtype=float)
    return reference_run.reference_engine.cylinder_pressure(angles).tolist()


def run(fmu_path, pressures, fast, derivatives):
    """The outputs after each of STEPS 1-degree steps, from a fresh instance."""
    slave, references = reference_run.open_slave(fmu_path, instance_name="stepper")
    step = math.radians(1.0) / reference_run.CRANK_SPEED
    outputs = [references[name] for name in OUTPUTS]
    p_cyl = references["p_cyl"]
    rows = []
    try:
        stepper = reference_run.Stepper(slave, [p_cyl], outputs)
        for k in range(STEPS):
            slope = (pressures[k + 1] - pressures[k]) / step
            if fast:
                values = stepper.step(k * step, step, (pressures[k],), (slope,) if derivatives else None)
                rows.append(values.copy())
            else:
                slave.setReal([p_cyl], [pressures[k]])
                if derivatives:
                    slave.setRealInputDerivatives([p_cyl], [1], [slope])
                slave.doStep(currentCommunicationPoint=k * step, communicationStepSize=step)
                rows.append(np.array(slave.getReal(outputs)))
        slave.terminate()
    finally:
        slave.freeInstance()
    return np.array(rows)


@pytest.mark.parametrize("derivatives", [True, False], ids=["interpolated", "held"])
def test_stepper_gives_fmpys_outputs_bit_for_bit(fmu_path, pressures, derivatives):
    fast = run(fmu_path, pressures, True, derivatives)
    slow = run(fmu_path, pressures, False, derivatives)
    assert fast.shape == (STEPS, len(OUTPUTS))
    # The pack moved: land 2 filled and ring 1 lifted at some point of the run.
    assert fast[:, 0].max() > 2.0 * fast[0, 0]
    assert np.ptp(fast[:, 2]) > 1e-6
    assert np.array_equal(fast.view(np.uint64), slow.view(np.uint64))


def test_a_refused_step_raises_and_the_instance_goes_on(fmu_path, pressures):
    slave, references = reference_run.open_slave(fmu_path, instance_name="stepper_refused")
    step = math.radians(1.0) / reference_run.CRANK_SPEED
    try:
        stepper = reference_run.Stepper(slave, [references["p_cyl"]], [references["land2.p"]])
        stepper.step(0.0, step, (pressures[0],))
        # The next step must start where the last one ended: 0.0 is refused.
        with pytest.raises(FMICallException, match="fmi2DoStep failed with status 3") as raised:
            stepper.step(0.0, step, (pressures[1],))
        assert raised.value.function == "fmi2DoStep"
        # A negative pressure is refused by fmi2SetReal, before any step.
        with pytest.raises(FMICallException, match="fmi2SetReal"):
            stepper.step(step, step, (-1.0,))
        land2 = stepper.step(step, step, (pressures[1],))[0]
        assert land2 > 0.0 and stepper.read()[0] == land2
    finally:
        slave.freeInstance()


def test_the_fmu_is_extracted_once_and_every_instance_loads_its_library(fmu_path):
    # One library for the process: the film tables one instance built, the next finds.
    first, description = reference_run.extracted(fmu_path)
    again, _ = reference_run.extracted(fmu_path)
    assert first == again and description.guid
    libraries = []
    for name in ("kept1", "kept2"):
        slave, _ = reference_run.open_slave(fmu_path, instance_name=name)
        libraries.append(pathlib.Path(slave.dll._name).resolve())
        slave.freeInstance()
    assert libraries[0] == libraries[1]
    assert libraries[0].is_relative_to(pathlib.Path(first).resolve())


def extraction_directory(fmu_path):
    """In a worker: where this process extracted the FMU."""
    return reference_run.extracted(fmu_path)[0]


def test_a_worker_pool_leaves_no_extraction_behind(fmu_path):
    # The study's pools let their workers exit (close, join) instead of terminating them,
    # so that each worker's exit handler removes the FMU it extracted.
    sys.path.insert(0, str(ROOT / "examples" / "paper"))
    import runner

    with runner.worker_pool(2) as pool:
        directories = pool.map(extraction_directory, [str(fmu_path)] * 4, chunksize=1)
        assert all(pathlib.Path(directory, "binaries").is_dir() for directory in directories)
    assert directories and not any(pathlib.Path(directory).exists() for directory in directories)
