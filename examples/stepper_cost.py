"""What a 1-degree cycle of the reference case costs when Python drives the FMU, three
ways, in alternating cycles of one instance (after 10 cycles to settle), medians of 12:

* examples/reference_run.py's Stepper (ctypes function pointers, arrays made once): p_cyl
  with its derivative, fmi2DoStep, six outputs read;
* the same calls through fmpy's FMU2Slave methods (new ctypes arrays and lists each call);
* the Stepper with the input held (fmi2SetReal, no derivative): against
  examples/benchmark.rs's held figure through the same C functions from Rust, what Python
  adds.

A benchmark, not a test: the figures depend on the machine and its load.
Usage: python examples/stepper_cost.py [--fmu PATH]
"""
import argparse
import math
import pathlib
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import reference_run  # noqa: E402

NAMES = ("land2.p", "land3.p", "ring1.lift", "ring2.lift", "ring3.lift", "blowby.mass")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", type=pathlib.Path, default=reference_run.DEFAULT_FMU)
    arguments = parser.parse_args(argv)
    slave, references = reference_run.open_slave(arguments.fmu, instance_name="stepper_cost")
    outputs = [references[name] for name in NAMES]
    p_cyl = references["p_cyl"]
    stepper = reference_run.Stepper(slave, [p_cyl], outputs)
    step = math.radians(1.0) / reference_run.CRANK_SPEED
    pressure = reference_run.reference_engine.cylinder_pressure(np.arange(721.0)).tolist()
    slope = [(pressure[k + 1] - pressure[k]) / step for k in range(720)]
    k = 0

    def stepper_cycle():
        nonlocal k
        for _ in range(720):
            stepper.step(k * step, step, (pressure[k % 720],), (slope[k % 720],))
            k += 1

    def fmpy_cycle():
        nonlocal k
        for _ in range(720):
            slave.setReal([p_cyl], [pressure[k % 720]])
            slave.setRealInputDerivatives([p_cyl], [1], [slope[k % 720]])
            slave.doStep(currentCommunicationPoint=k * step, communicationStepSize=step)
            slave.getReal(outputs)
            k += 1

    def held_cycle():
        nonlocal k
        for _ in range(720):
            stepper.step(k * step, step, (pressure[k % 720],))
            k += 1

    try:
        for _ in range(10):
            stepper_cycle()
        ways = {"Stepper": stepper_cycle, "fmpy's methods": fmpy_cycle, "Stepper, held input": held_cycle}
        times = {name: [] for name in ways}
        for _ in range(12):
            for name, cycle in ways.items():
                start = time.perf_counter()
                cycle()
                times[name].append(time.perf_counter() - start)
        slave.terminate()
    finally:
        slave.freeInstance()
    for name, values in times.items():
        print(f"{name:32s} {statistics.median(values) * 1e3:6.2f} ms a cycle")
    ratio = statistics.median(times["fmpy's methods"]) / statistics.median(times["Stepper"])
    print(f"fmpy's methods / Stepper: {ratio:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
