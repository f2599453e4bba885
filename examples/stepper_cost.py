"""What a 1-degree cycle of the reference case costs when Python drives the FMU: each way
runs 10 cycles from a fresh instance (as `examples/benchmark.rs` does through the same C
functions from Rust, so the figures compare with its real-time factors), the ways in
turn, medians of `--rounds`:

* examples/reference_run.py's Stepper (ctypes function pointers, arrays made once): p_cyl
  with its derivative, fmi2DoStep, six outputs read;
* the same calls through fmpy's FMU2Slave methods (new ctypes arrays and lists each call);
* the Stepper with the input held (fmi2SetReal, no derivative), six outputs read;
* the least a Python loop can do: fmi2SetReal and fmi2DoStep through the Stepper's
  pointers, nothing read.

A benchmark, not a test: the figures depend on the machine and its load.
Usage: python examples/stepper_cost.py [--fmu PATH] [--rounds 5]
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
CYCLES = 10


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", type=pathlib.Path, default=reference_run.DEFAULT_FMU)
    parser.add_argument("--rounds", type=int, default=5)
    arguments = parser.parse_args(argv)
    step = math.radians(1.0) / reference_run.CRANK_SPEED
    pressure = reference_run.reference_engine.cylinder_pressure(np.arange(721.0)).tolist()
    slope = [(pressure[k + 1] - pressure[k]) / step for k in range(720)]
    steps = range(CYCLES * 720)

    def interpolated(slave, stepper, _outputs, _p_cyl):
        for k in steps:
            stepper.step(k * step, step, (pressure[k % 720],), (slope[k % 720],))

    def fmpy_methods(slave, _stepper, outputs, p_cyl):
        for k in steps:
            slave.setReal([p_cyl], [pressure[k % 720]])
            slave.setRealInputDerivatives([p_cyl], [1], [slope[k % 720]])
            slave.doStep(currentCommunicationPoint=k * step, communicationStepSize=step)
            slave.getReal(outputs)

    def held(slave, stepper, _outputs, _p_cyl):
        for k in steps:
            stepper.step(k * step, step, (pressure[k % 720],))

    def least(slave, stepper, _outputs, _p_cyl):
        component, values, inputs = stepper._component, stepper._values, stepper._inputs
        set_real, do_step = stepper._set_real, stepper._do_step
        for k in steps:
            values[0] = pressure[k % 720]
            set_real(component, inputs, 1, values)
            do_step(component, k * step, step, 1)

    ways = {"Stepper, interpolated": interpolated, "fmpy's methods, interpolated": fmpy_methods,
            "Stepper, held": held, "set + step only, held": least}
    times = {name: [] for name in ways}
    for round_ in range(arguments.rounds):
        for name, way in ways.items():
            slave, references = reference_run.open_slave(arguments.fmu, instance_name=f"cost{round_}")
            outputs = [references[name] for name in NAMES]
            try:
                stepper = reference_run.Stepper(slave, [references["p_cyl"]], outputs)
                start = time.perf_counter()
                way(slave, stepper, outputs, references["p_cyl"])
                times[name].append((time.perf_counter() - start) / CYCLES)
                slave.terminate()
            finally:
                slave.freeInstance()
    cycle = 4.0 * math.pi / reference_run.CRANK_SPEED
    for name, values in times.items():
        median = statistics.median(values)
        print(f"{name:30s} {median * 1e3:6.2f} ms a cycle, real-time factor {cycle / median:5.2f}")
    ratio = statistics.median(times["fmpy's methods, interpolated"]) / statistics.median(times["Stepper, interpolated"])
    print(f"fmpy's methods / Stepper: {ratio:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
