"""Run RingPack on the reference engine cycle by cycle until the ring pack is periodic.

Shared by the calibration (calibrate.py) and the Table 1 study (study.py). One case is a
set of start values for the FMU's parameters; it runs at 1-degree communication steps with
the reference cylinder pressure of examples/reference_engine.py, given piecewise linearly
(value and slope at every communication point, as examples/reference_run.py does), until
the blow-by and the peak land pressures of the last cycles stop changing.

Periodic means: from cycle `min_cycles` on, the per-cycle blow-by and the peak second- and
third-land pressures each changed by less than `tolerance` (relative) over each of the last
two cycles. The settled values are those of the last cycle. A case that is not periodic by
`max_cycles` is reported as such, with its last cycle's values.
"""
import contextlib
import dataclasses
import math
import multiprocessing
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import reference_run  # noqa: E402  (needs the examples directory on sys.path)

DEFAULT_FMU = reference_run.DEFAULT_FMU
STEP_DEGREES = 1.0
SAMPLES_PER_CYCLE = 720
CYCLE_DURATION = 4.0 * math.pi / reference_run.CRANK_SPEED   # s
STEP = math.radians(STEP_DEGREES) / reference_run.CRANK_SPEED

# Sampled every communication point for the figures and the per-cycle metrics.
TRACE_OUTPUTS = (
    ["p_cyl", "land2.p", "land3.p", "groove1.p", "groove2.p", "groove3.p", "p_crankcase", "blowby.mdot",
     "blowby.mass", "cylinder.outflow_mass", "blowback.per_cycle", "crevice.per_cycle", "engine.trapped_mass",
     "piston.a"]
    + [f"ring{ring}.{name}" for ring in (1, 2, 3)
       for name in ("lift", "lift_ID", "lift_OD", "twist", "mdot_gap", "mdot_flank", "mdot_upper_flank",
                    "mdot_face")]
)


class RunnerError(Exception):
    """The FMU is missing, refused a parameter or failed a step."""


@dataclasses.dataclass
class Cycle:
    """Per-cycle metrics, SI units (Pa, kg, kg/s)."""
    cycle: int
    peak_land2_pressure: float
    peak_land3_pressure: float
    blowby: float                  # kg, from the cumulative blow-by at the cycle boundaries
    blowby_fraction: float         # of the mass trapped at inlet valve closing
    groove_inflow: list            # kg per cycle over each ring's upper flank, downward part
    peak_groove_inflow: list       # kg/s, peak downward flow over each ring's upper flank
    ring_leakage: list             # kg per cycle past each ring (end gap + lower flank + face), downward part
    peak_ring_leakage: list        # kg/s, its peak
    face_leakage: list             # kg per cycle across each ring's face while it collapses, downward part
    blowback: float                # kg
    crevice_return: float          # kg


@dataclasses.dataclass
class CaseRun:
    parameters: dict
    cycles: list                   # [Cycle]
    periodic: bool
    trace: dict                    # name -> array over the last cycle (721 samples), plus angle_deg

    @property
    def settled(self):
        return self.cycles[-1]


def relative_change(new, old):
    return abs(new - old) / max(abs(old), 1e-300)


def is_periodic(cycles, min_cycles, tolerance):
    """The last three cycles agree within `tolerance` in blow-by and peak land pressures."""
    if len(cycles) < max(min_cycles, 3):
        return False
    for later, earlier in ((cycles[-1], cycles[-2]), (cycles[-2], cycles[-3])):
        for field in ("blowby", "peak_land2_pressure", "peak_land3_pressure"):
            if relative_change(getattr(later, field), getattr(earlier, field)) >= tolerance:
                return False
    return True


def cycle_metrics(number, samples):
    """Metrics of one cycle from its 721 samples (both boundaries included)."""
    time = STEP * np.arange(samples["land2.p"].size)
    inflow = [np.clip(samples[f"ring{ring}.mdot_upper_flank"], 0.0, None) for ring in (1, 2, 3)]
    leakage = [np.clip(samples[f"ring{ring}.mdot_gap"] + samples[f"ring{ring}.mdot_flank"]
                       + samples[f"ring{ring}.mdot_face"], 0.0, None)
               for ring in (1, 2, 3)]
    face = [np.clip(samples[f"ring{ring}.mdot_face"], 0.0, None) for ring in (1, 2, 3)]
    return Cycle(
        cycle=number,
        peak_land2_pressure=float(samples["land2.p"].max()),
        peak_land3_pressure=float(samples["land3.p"].max()),
        blowby=float(samples["blowby.mass"][-1] - samples["blowby.mass"][0]),
        blowby_fraction=float((samples["blowby.mass"][-1] - samples["blowby.mass"][0])
                              / max(samples["engine.trapped_mass"][-1], 1e-300)),
        groove_inflow=[float(np.trapezoid(flow, time)) for flow in inflow],
        peak_groove_inflow=[float(flow.max()) for flow in inflow],
        ring_leakage=[float(np.trapezoid(flow, time)) for flow in leakage],
        peak_ring_leakage=[float(flow.max()) for flow in leakage],
        face_leakage=[float(np.trapezoid(flow, time)) for flow in face],
        blowback=float(samples["blowback.per_cycle"][-1]),
        crevice_return=float(samples["crevice.per_cycle"][-1]),
    )


@contextlib.contextmanager
def worker_pool(workers):
    """A pool of `workers` spawned processes that, when the block ends normally, lets them
    finish and exit (close, join) instead of killing them (a Pool's own `with` terminates
    it): a worker that exits runs its exit handlers, which remove the FMU it extracted
    (`reference_run.extracted`). On an error the pool is terminated."""
    pool = multiprocessing.get_context("spawn").Pool(workers)
    try:
        yield pool
        pool.close()
        pool.join()
    finally:
        pool.terminate()


def reference_pressure():
    """The reference cylinder pressure (Pa) at the runs' communication points of a cycle,
    0 to 720 degrees: what `run_case` drives the FMU with. A study computes it once and
    hands it to its worker processes, which then need neither the engine model's tuning
    nor scipy (0.8 s of each worker's start)."""
    angles = np.arange(SAMPLES_PER_CYCLE + 1) * STEP_DEGREES
    return reference_run.reference_engine.cylinder_pressure(angles)


def run_case(parameters, fmu_path=DEFAULT_FMU, max_cycles=30, min_cycles=8, tolerance=0.005,
             progress=None, pressure_kick=None, cylinder_pressure=None):
    """Run one case until periodic (see the module docstring). `parameters` maps FMU
    variable names to start values. `progress(cycle)` is called after every cycle.
    `pressure_kick` = (scale, cycles) starts the run with the cylinder pressure scaled by
    `scale` for its first `cycles` cycles, another way into the periodic state (or into
    another one); periodicity is then judged from the third cycle after the kick on.
    `cylinder_pressure`: the samples of `reference_pressure()`, if already computed."""
    try:
        slave, references = reference_run.open_slave(fmu_path, parameters, instance_name="paper")
    except reference_run.ReferenceRunError as error:
        raise RunnerError(str(error)) from error
    outputs = [references[name] for name in TRACE_OUTPUTS]
    angles = np.arange(SAMPLES_PER_CYCLE + 1) * STEP_DEGREES
    p_cyl = reference_pressure() if cylinder_pressure is None else np.asarray(cylinder_pressure, dtype=float)
    slopes = np.diff(p_cyl) / STEP
    cycles, periodic = [], False
    kick_scale, kick_cycles = pressure_kick or (1.0, 0)
    min_cycles = max(min_cycles, kick_cycles + 3)
    try:
        stepper = reference_run.Stepper(slave, [references["p_cyl"]], outputs)
        rows = np.zeros((SAMPLES_PER_CYCLE + 1, len(outputs)))
        rows[0] = stepper.read()
        time = 0.0
        for number in range(1, max_cycles + 1):
            scale = kick_scale if number <= kick_cycles else 1.0
            pressures, rates = (scale * p_cyl).tolist(), (scale * slopes).tolist()
            for k in range(SAMPLES_PER_CYCLE):
                rows[k + 1] = stepper.step(time, STEP, (pressures[k],), (rates[k],))
                time = (number - 1) * CYCLE_DURATION + (k + 1) * STEP
            samples = {name: rows[:, column].copy() for column, name in enumerate(TRACE_OUTPUTS)}
            cycles.append(cycle_metrics(number, samples))
            if progress:
                progress(number)
            periodic = is_periodic(cycles, min_cycles, tolerance)
            if periodic:
                break
            rows[0] = rows[-1]
        slave.terminate()
    except Exception as error:  # fmpy raises plain Exceptions for FMI errors
        raise RunnerError(f"simulation failed after {len(cycles)} cycles: {error}") from error
    finally:
        slave.freeInstance()
    samples["angle_deg"] = angles
    return CaseRun(parameters=dict(parameters), cycles=cycles, periodic=periodic, trace=samples)


def start_values(fmu_path=DEFAULT_FMU):
    """Every parameter's start value in the FMU's model description."""
    from fmpy import read_model_description
    description = read_model_description(str(fmu_path))
    return {variable.name: float(variable.start) for variable in description.modelVariables
            if variable.causality == "parameter" and variable.start is not None}
