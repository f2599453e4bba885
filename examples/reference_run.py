"""Reference run of RingPack: the SOKAN SK-MDF300 diesel at 3600 rpm, full load.

The main job of the project (scripts/reference.sh builds the FMU, then runs this).
It drives target/fmu/RingPack.fmu with fmpy for a number of 720-degree cycles,
with the cylinder pressure of examples/reference_engine.py as input, then

* prints a per-cycle summary (peak second- and third-land pressures, blow-by in
  g, mg, L/min and % of the trapped charge, blow-back and crevice return,
  ring-pack friction mean effective pressure and peak top-ring friction force),
  the mean over the periodic cycles 17..N, and the values of Hernandez-Comas et
  al., Lubricants 2021, 9, 25, for comparison;
* writes, over the last simulated cycle, the counterparts of the paper's
  Fig. 10 (pressures.png), Fig. 11 (ring_lifts.png) and Fig. 12 (flows.png),
  plus the blow-by of every cycle (blowby_per_cycle.png) and the ring-liner
  oil films, friction forces and ring edge lifts (film_friction.png).

Conventions: crank angle 0 = firing TDC, one cycle is 0..720 deg (expansion,
exhaust, intake, compression). Time and crank angle agree because the crank
speed is set in the FMU (omega), and the FMU's theta output is checked against
omega * time.

The cylinder pressure is sampled at every communication point and given to the
FMU with its slope towards the next sample, so that it follows the reference
curve piecewise linearly inside each step (the comment above simulate() says
why this script drives fmpy's FMU2Slave rather than simulate_fmu). Outputs are
sampled at the communication points: use --step-deg 0.1 (about 2 s for 10
cycles) to resolve the short flow bursts in and out of groove 1.

Usage: python examples/reference_run.py [--cycles N] [--fmu PATH] [--out DIR]
[--step-deg DEG] [--parameters FILE] (start values, e.g. examples/paper/calibrated.json). The function run() is the importable entry point (used by
tests/test_reference_run.py).
"""
import argparse
import dataclasses
import math
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import reference_engine  # noqa: E402  (needs the examples directory on sys.path)

DEFAULT_FMU = ROOT / "target" / "fmu" / "RingPack.fmu"
DEFAULT_OUT_DIR = ROOT / "examples" / "out"

# Operating point. The FMU's default omega start value (376.99 rad/s) is rounded,
# so the crank speed is always given explicitly.
ENGINE_SPEED_RPM = reference_engine.ENGINE_SPEED_RPM
CRANK_SPEED = ENGINE_SPEED_RPM * math.pi / 30.0   # rad/s
CRANKCASE_PRESSURE = 101300.0                      # Pa
LINER_TEMPERATURE = 430.0                          # K
CYCLE_DEGREES = 720.0
FIRST_PERIODIC_CYCLE = 17  # the pack settles over about fifteen cycles (README, Speed)

BAR = 1.0e5            # Pa
MILLIGRAM = 1.0e-6     # kg
GRAM = 1.0e-3          # kg
GRAM_PER_SECOND = 1.0e-3                # kg/s
LITRE_PER_MINUTE = 1.0e-3 / 60.0        # m^3/s

# Hernandez-Comas et al., Lubricants 2021, 9, 25 (their ring data are not
# published: RingPack runs with typical default ring-pack data).
PAPER = {
    "peak_land2_pressure": 3.89 * BAR,
    "peak_land3_pressure": 1.59 * BAR,
    "blowby_mass": 0.001 * GRAM,
    "blowby_fraction": 0.005,
}

RINGS = (1, 2, 3)
OUTPUTS = (
    ["theta", "p_cyl", "p_crankcase", "land2.p", "land3.p",
     "groove1.p", "groove2.p", "groove3.p", "piston.v"]
    + [f"ring{ring}.{name}" for ring in RINGS for name in ("lift", "lift_ID", "lift_OD", "twist")]
    + [f"ring{ring}.{flow}" for ring in RINGS for flow in ("mdot_gap", "mdot_flank", "mdot_upper_flank")]
    + [f"ring{ring}.{name}" for ring in RINGS for name in ("h_film", "F_friction", "W_asperity")]
    + ["blowby.mdot", "blowby.mass", "blowby.per_cycle", "blowby.Vdot", "blowby.fraction",
       "blowback.mdot", "blowback.per_cycle", "crevice.mdot_return", "crevice.per_cycle",
       "engine.trapped_mass", "friction.F", "friction.power", "friction.fmep", "oil.eta"]
)

STROKES = ("expansion", "exhaust", "intake", "compression")
PLOT_NAMES = ("pressures.png", "ring_lifts.png", "flows.png", "blowby_per_cycle.png",
              "film_friction.png")
MICROMETRE = 1.0e-6    # m


class ReferenceRunError(Exception):
    """The FMU is missing, the options are invalid or the simulation failed."""


@dataclasses.dataclass
class CycleSummary:
    """One 720-degree cycle, SI units (Pa, kg, m^3/s, fractions)."""
    cycle: int                         # 1-based
    peak_land2_pressure: float
    peak_land3_pressure: float
    peak_cylinder_pressure: float
    blowby_mass: float                 # blowby.per_cycle, read at the cycle's end
    blowby_mass_cumulative: float      # difference of blowby.mass at the cycle boundaries
    blowby_volume_flow: float          # blowby.Vdot, crankcase conditions
    blowby_fraction: float             # blowby.fraction, of the trapped mass
    trapped_mass: float                # engine.trapped_mass
    blowback_mass: float
    crevice_return_mass: float
    friction_fmep: float               # friction.fmep (Pa), ring-pack friction over the cycle
    peak_top_ring_friction: float      # max |ring1.F_friction| over the cycle (N)
    readout_sample: int                # sample index the per-cycle outputs were read at


@dataclasses.dataclass
class ReferenceRun:
    """Everything a run produced: the raw fmpy result, the per-cycle summary, the plots."""
    result: np.ndarray                 # fmpy structured array, one row per communication point
    summary: list
    samples_per_cycle: int
    step_degrees: float
    plots: list

    def boundary_index(self, cycle):
        """Sample index of the end of cycle `cycle` (0 = start of the simulation)."""
        return cycle * self.samples_per_cycle

    def mean(self, field):
        """Mean of a CycleSummary field over the periodic cycles 17..N."""
        return float(np.mean([getattr(row, field) for row in periodic_cycles(self.summary)]))


def periodic_cycles(summary):
    """The cycles from FIRST_PERIODIC_CYCLE on, or the last one for short runs."""
    rows = [row for row in summary if row.cycle >= FIRST_PERIODIC_CYCLE]
    return rows if rows else summary[-1:]


# ---------------------------------------------------------------------------
# Simulation


def samples_per_cycle(step_degrees):
    """Communication steps per 720-degree cycle; the step must divide 720 deg."""
    if not step_degrees > 0.0:
        raise ReferenceRunError(f"--step-deg must be positive, got {step_degrees}")
    count = round(CYCLE_DEGREES / step_degrees)
    if count < 1 or abs(count * step_degrees - CYCLE_DEGREES) > 1e-9 * CYCLE_DEGREES:
        raise ReferenceRunError(f"--step-deg {step_degrees} does not divide the 720-degree cycle")
    return count


def input_signals(cycles, step_degrees):
    """fmpy input table: time, p_cyl (reference engine), omega, p_crankcase, T_liner.

    One row per communication point, so fmpy's interpolation returns the
    samples themselves (see the comment below on how they are applied).
    """
    count = cycles * samples_per_cycle(step_degrees)
    step = math.radians(step_degrees) / CRANK_SPEED
    time = step * np.arange(count + 1)
    signals = np.zeros(time.size, dtype=[("time", np.float64), ("p_cyl", np.float64),
                                         ("omega", np.float64), ("p_crankcase", np.float64),
                                         ("T_liner", np.float64)])
    signals["time"] = time
    signals["p_cyl"] = reference_engine.cylinder_pressure(np.degrees(CRANK_SPEED * time))
    signals["omega"] = CRANK_SPEED
    signals["p_crankcase"] = CRANKCASE_PRESSURE
    signals["T_liner"] = LINER_TEMPERATURE
    return signals


# How the inputs reach the FMU. fmpy's simulate_fmu (0.3.32) sets each input to its
# value at the start of every fmi2DoStep and sends no input derivatives unless asked
# (set_input_derivatives=True), and that option is unusable here: its derivative buffer
# holds exactly 9 values (a ValueError with our 4 inputs) and it sends the slope of the
# segment that ends at the communication point, not the one that starts there. Held
# inputs turn the steep cylinder pressure into a staircase that lags half a step, and
# the ring pack's response to that staircase wanders from cycle to cycle by several
# percent. RingPack declares canInterpolateInputs, so this script drives fmpy's
# FMU2Slave itself: at every communication point it sets p_cyl and its derivative
# towards the next sample (fmi2SetRealInputDerivatives, order 1), which makes p_cyl the
# piecewise-linear reference curve inside each step. A step the FMU discards (solver
# failure) raises an error here instead of being retried.


def load_parameters(path):
    """The parameter set (variable name -> start value) of a JSON file with a "parameters"
    map, such as examples/paper/calibrated.json."""
    import json
    try:
        return json.loads(pathlib.Path(path).read_text())["parameters"]
    except (OSError, ValueError, KeyError) as error:
        raise ReferenceRunError(f"cannot read parameters from {path}: {error}") from error


# Extracted FMUs of this process: (path, mtime, size) -> (directory, model description).
_EXTRACTED = {}


def extracted(fmu_path):
    """The FMU unzipped once per process (into a temporary directory removed at exit) and
    its model description. fmpy's `extract` makes a new directory at every call, and each
    new directory's binary is a new library to the dynamic loader, with its own empty
    face-table cache (src/model/film.rs, FACE_CACHE): every instance paid the build of the
    ring faces' film tables (0.4 s then; 0.09 s since their active sets start warm)."""
    from fmpy import extract, read_model_description
    fmu_path = pathlib.Path(fmu_path).resolve()
    status = fmu_path.stat()
    key = (str(fmu_path), status.st_mtime_ns, status.st_size)
    if key not in _EXTRACTED:
        import atexit
        import shutil
        directory = extract(str(fmu_path))
        atexit.register(shutil.rmtree, directory, ignore_errors=True)
        _EXTRACTED[key] = (directory, read_model_description(directory))
    return _EXTRACTED[key]


def open_slave(fmu_path, parameters=None, instance_name="reference_run"):
    """The FMU instantiated at the reference operating point (omega, p_crankcase, T_liner)
    with `parameters` as start values, out of initialization mode; returns (slave,
    value references by name). The caller frees the slave."""
    from fmpy.fmi2 import FMU2Slave

    fmu_path = pathlib.Path(fmu_path)
    if not fmu_path.is_file():
        raise ReferenceRunError(f"FMU not found: {fmu_path} (build it with "
                                "`cargo run --release -p fmu-build` or pass --fmu PATH)")
    directory, description = extracted(fmu_path)
    references = {variable.name: variable.valueReference for variable in description.modelVariables}
    unknown = sorted(set(parameters or {}) - set(references))
    if unknown:
        raise ReferenceRunError(f"{fmu_path} has no variable named {', '.join(map(repr, unknown))}")
    slave = FMU2Slave(guid=description.guid, unzipDirectory=directory,
                      modelIdentifier=description.coSimulation.modelIdentifier, instanceName=instance_name)
    try:
        slave.instantiate()
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.setReal([references["omega"], references["p_crankcase"], references["T_liner"]],
                      [CRANK_SPEED, CRANKCASE_PRESSURE, LINER_TEMPERATURE])
        for name, value in (parameters or {}).items():
            slave.setReal([references[name]], [float(value)])
        slave.exitInitializationMode()
    except Exception as error:  # fmpy raises plain Exceptions for FMI errors
        slave.freeInstance()
        raise ReferenceRunError(f"initialization of {fmu_path} failed: {error}") from error
    return slave, references


class Stepper:
    """One communication step of an open FMU2Slave: `fmi2SetReal` and
    `fmi2SetRealInputDerivatives` (order 1) of the inputs, `fmi2DoStep`, `fmi2GetReal` of
    the outputs, through ctypes function pointers of the slave's library with arrays made
    once. fmpy's FMU2Slave methods build new ctypes arrays and Python lists at every call:
    a 1-degree cycle of the reference case takes 1.3 times as long through them
    (examples/stepper_cost.py). Statuses above fmi2Warning raise fmpy's FMICallException,
    as its methods do.

    `outputs` is a NumPy view of the values read by the last `step` or `read`: copy what
    must outlive the next call."""

    def __init__(self, slave, inputs, outputs):
        from ctypes import POINTER, c_size_t
        from fmpy.fmi1 import FMICallException
        from fmpy.fmi2 import fmi2Boolean, fmi2Component, fmi2Integer, fmi2Real, fmi2ValueReference

        self._component = slave.component
        references = POINTER(fmi2ValueReference)

        def function(name, *argtypes):
            pointer = slave.dll[name]  # a new pointer: fmpy's own keeps its argtypes
            pointer.argtypes = (fmi2Component, *argtypes)
            pointer.restype = fmi2Integer
            return pointer

        self._set_real = function("fmi2SetReal", references, c_size_t, POINTER(fmi2Real))
        self._set_derivatives = function("fmi2SetRealInputDerivatives", references, c_size_t,
                                         POINTER(fmi2Integer), POINTER(fmi2Real))
        self._do_step = function("fmi2DoStep", fmi2Real, fmi2Real, fmi2Boolean)
        self._get_real = function("fmi2GetReal", references, c_size_t, POINTER(fmi2Real))
        self._inputs = (fmi2ValueReference * len(inputs))(*inputs)
        self._values = (fmi2Real * len(inputs))()
        self._orders = (fmi2Integer * len(inputs))(*[1] * len(inputs))
        self._slopes = (fmi2Real * len(inputs))()
        self._outputs = (fmi2ValueReference * len(outputs))(*outputs)
        self._read = (fmi2Real * len(outputs))()
        self._input_count, self._output_count = len(inputs), len(outputs)
        self.outputs = np.ctypeslib.as_array(self._read)
        self._exception = FMICallException

    def _fail(self, name, status):
        raise self._exception(function=name, status=status)

    def read(self):
        """The outputs now (a view, see the class)."""
        status = self._get_real(self._component, self._outputs, self._output_count, self._read)
        if status > 1:  # fmi2Discard, fmi2Error, fmi2Fatal
            self._fail("fmi2GetReal", status)
        return self.outputs

    def step(self, time, size, values, slopes=None):
        """Set the inputs to `values` (with `slopes` as their first derivatives, or none
        given: held inputs), step from `time` by `size`, and return the outputs."""
        component, inputs, count = self._component, self._inputs, self._input_count
        for k, value in enumerate(values):
            self._values[k] = value
        status = self._set_real(component, inputs, count, self._values)
        if status > 1:
            self._fail("fmi2SetReal", status)
        if slopes is not None:
            for k, slope in enumerate(slopes):
                self._slopes[k] = slope
            status = self._set_derivatives(component, inputs, count, self._orders, self._slopes)
            if status > 1:
                self._fail("fmi2SetRealInputDerivatives", status)
        status = self._do_step(component, time, size, 1)
        if status > 1:
            self._fail("fmi2DoStep", status)
        return self.read()


def simulate(fmu_path, cycles, step_degrees, parameters=None):
    """Run the FMU for `cycles` cycles; returns a structured array (time, OUTPUTS...)
    with one row at the start and one after every communication step. `parameters`
    maps variable names to start values set before initialization ends."""
    if cycles < 1:
        raise ReferenceRunError(f"--cycles must be at least 1, got {cycles}")
    signals = input_signals(cycles, step_degrees)
    step = math.radians(step_degrees) / CRANK_SPEED
    slave, references = open_slave(fmu_path, parameters)
    output_references = [references[name] for name in OUTPUTS]
    result = np.zeros(signals.size, dtype=[("time", np.float64)] + [(name, np.float64) for name in OUTPUTS])
    try:
        stepper = Stepper(slave, [references["p_cyl"]], output_references)
        values = np.zeros((signals.size, len(OUTPUTS)))
        values[0] = stepper.read()
        times, pressures = signals["time"].tolist(), signals["p_cyl"].tolist()
        for k in range(signals.size - 1):
            slope = (pressures[k + 1] - pressures[k]) / step
            values[k + 1] = stepper.step(times[k], step, (pressures[k],), (slope,))
        slave.terminate()
        result["time"] = signals["time"]
        for column, name in enumerate(OUTPUTS):
            result[name] = values[:, column]
    except Exception as error:  # fmpy raises plain Exceptions for FMI errors
        raise ReferenceRunError(f"simulation of {fmu_path} failed: {error}") from error
    finally:
        slave.freeInstance()
    check_crank_angle(result)
    return result


def check_crank_angle(result):
    """The FMU's theta must equal omega * time (mod 720 deg): otherwise omega was not applied."""
    cycle = 4.0 * math.pi
    difference = result["theta"] - CRANK_SPEED * result["time"]
    difference = np.mod(difference + cycle / 2.0, cycle) - cycle / 2.0   # in [-2 pi, 2 pi)
    worst = float(np.max(np.abs(difference)))
    if worst > 1e-6:
        raise ReferenceRunError(f"FMU crank angle differs from omega * time by up to "
                                f"{math.degrees(worst):.3g} deg: was omega applied?")


# ---------------------------------------------------------------------------
# Per-cycle summary


def summarise_cycles(result, per_cycle):
    """One CycleSummary per completed cycle.

    The FMU updates its per-cycle outputs when theta crosses 0 mod 4 pi. The
    communication point at the end of cycle k lies on that boundary (the FMU
    completes the cycle there), so the outputs are read at sample k * per_cycle
    and checked against the difference of the cumulative blowby.mass at the
    cycle boundaries. If they do not match there (the boundary fell just after
    the sample), the first sample of the next cycle is used, when there is one.
    """
    cycles = (result.size - 1) // per_cycle
    mass = result["blowby.mass"]
    summary = []
    for cycle in range(1, cycles + 1):
        start, end = (cycle - 1) * per_cycle, cycle * per_cycle
        cumulative = float(mass[end] - mass[start])
        readout = end
        if not matches(result["blowby.per_cycle"][end], cumulative) and end + 1 < result.size:
            readout = end + 1
        row = result[readout]
        window = result[start:end + 1]
        summary.append(CycleSummary(
            cycle=cycle,
            peak_land2_pressure=float(window["land2.p"].max()),
            peak_land3_pressure=float(window["land3.p"].max()),
            peak_cylinder_pressure=float(window["p_cyl"].max()),
            blowby_mass=float(row["blowby.per_cycle"]),
            blowby_mass_cumulative=cumulative,
            blowby_volume_flow=float(row["blowby.Vdot"]),
            blowby_fraction=float(row["blowby.fraction"]),
            trapped_mass=float(row["engine.trapped_mass"]),
            blowback_mass=float(row["blowback.per_cycle"]),
            crevice_return_mass=float(row["crevice.per_cycle"]),
            friction_fmep=float(row["friction.fmep"]),
            peak_top_ring_friction=float(np.abs(window["ring1.F_friction"]).max()),
            readout_sample=readout,
        ))
    return summary


def matches(value, reference, relative=1e-9):
    return abs(value - reference) <= relative * max(abs(reference), 1e-30)


def print_summary(run):
    summary = run.summary
    header = (f"{'cycle':>5} {'land2 max':>9} {'land3 max':>9} {'blow-by':>9} {'blow-by':>8} "
              f"{'blow-by':>8} {'blow-by':>9} {'blow-back':>9} {'crevice':>9} {'FMEP':>7} "
              f"{'F1 max':>7}")
    units = (f"{'':>5} {'[bar]':>9} {'[bar]':>9} {'[g/cyc]':>9} {'[mg/cyc]':>8} "
             f"{'[L/min]':>8} {'[% trap]':>9} {'[mg/cyc]':>9} {'[mg/cyc]':>9} {'[bar]':>7} "
             f"{'[N]':>7}")

    def line(label, land2, land3, blowby, volume_flow, fraction, blowback, crevice, fmep,
             friction):
        return (f"{label:>5} {land2 / BAR:9.3f} {land3 / BAR:9.3f} {blowby / GRAM:9.6f} "
                f"{blowby / MILLIGRAM:8.4f} {volume_flow / LITRE_PER_MINUTE:8.3f} "
                f"{fraction * 100.0:9.3f} {blowback / MILLIGRAM:9.4f} {crevice / MILLIGRAM:9.4f} "
                f"{fmep / BAR:7.4f} {friction:7.2f}")

    print(f"RingPack reference run: SK-MDF300, {ENGINE_SPEED_RPM:.0f} rpm, full load, "
          f"{len(summary)} cycles, step {run.step_degrees:g} deg")
    print("(per-cycle outputs read at the end of each cycle; blow-by [mg] = blowby.per_cycle, "
          "crevice = return to the cylinder over ring 1's upper flank, FMEP = friction.fmep of "
          "the ring pack, F1 max = peak |ring1.F_friction|)")
    print(header)
    print(units)
    for row in summary:
        print(line(row.cycle, row.peak_land2_pressure, row.peak_land3_pressure, row.blowby_mass,
                   row.blowby_volume_flow, row.blowby_fraction, row.blowback_mass,
                   row.crevice_return_mass, row.friction_fmep, row.peak_top_ring_friction))
    periodic = periodic_cycles(summary)
    label = f"{periodic[0].cycle}..{periodic[-1].cycle}"
    mean = run.mean
    print("-" * len(header))
    print(line("mean", mean("peak_land2_pressure"), mean("peak_land3_pressure"), mean("blowby_mass"),
               mean("blowby_volume_flow"), mean("blowby_fraction"), mean("blowback_mass"),
               mean("crevice_return_mass"), mean("friction_fmep"), mean("peak_top_ring_friction"))
          + f"   (cycles {label})")
    blowby = np.array([row.blowby_mass for row in periodic])
    print(f"cycle-to-cycle blow-by over cycles {label}: {blowby.min() / MILLIGRAM:.4f} .. "
          f"{blowby.max() / MILLIGRAM:.4f} mg, standard deviation "
          f"{100.0 * blowby.std() / blowby.mean():.1f} % of the mean")
    peak_cylinder = mean("peak_cylinder_pressure")
    print(f"peak cylinder pressure {peak_cylinder / BAR:.2f} bar; peak land 2 / peak p_cyl = "
          f"{mean('peak_land2_pressure') / peak_cylinder:.4f}, peak land 3 / peak p_cyl = "
          f"{mean('peak_land3_pressure') / peak_cylinder:.4f}; trapped mass "
          f"{mean('trapped_mass') / GRAM:.4f} g")
    last = summary[-1]
    period = CYCLE_DEGREES / np.degrees(CRANK_SPEED)
    print(f"ring-pack friction, cycle {last.cycle}: FMEP {last.friction_fmep / BAR:.4f} bar "
          f"(mean power {last.friction_fmep * reference_engine.DISPLACED_VOLUME / period:.0f} W), peak top-ring "
          f"friction {last.peak_top_ring_friction:.1f} N; oil viscosity at the liner "
          f"({LINER_TEMPERATURE:.0f} K) {run.result['oil.eta'][-1] * 1e3:.2f} mPa s")
    # Film, friction and twist per ring over the last cycle.
    angle, rows = last_cycle(run)
    mid_stroke = np.zeros(len(angle), dtype=bool)
    for centre in (90.0, 270.0, 450.0, 630.0):
        mid_stroke |= np.abs(angle - centre) <= 20.0
    for ring in (1, 2, 3):
        film = rows[f"ring{ring}.h_film"]
        twist = np.degrees(rows[f"ring{ring}.twist"])
        friction = rows[f"ring{ring}.F_friction"]
        print(f"ring {ring}, cycle {last.cycle}: film {film.min() / MICROMETRE:.3f} um at "
              f"{angle[np.argmin(film)]:.0f} deg, {film[mid_stroke].min() / MICROMETRE:.2f}-"
              f"{film[mid_stroke].max() / MICROMETRE:.2f} um at mid-stroke; peak |friction| "
              f"{np.abs(friction).max():.1f} N; twist {twist.min():+.4f} .. {twist.max():+.4f} deg")
    deviation = max(abs(row.blowby_mass - row.blowby_mass_cumulative)
                    / max(abs(row.blowby_mass_cumulative), 1e-30) for row in summary)
    late = [row.cycle for row in summary if row.readout_sample != run.boundary_index(row.cycle)]
    print(f"check: blowby.per_cycle vs. differences of blowby.mass at the cycle boundaries: "
          f"max relative deviation {deviation:.1e}"
          + (f" (read one sample late for cycles {late})" if late else ""))
    print(f"paper (Hernandez-Comas et al. 2021, their unpublished ring data; ours are typical "
          f"defaults): peak land 2 {PAPER['peak_land2_pressure'] / BAR:.2f} bar, peak land 3 "
          f"{PAPER['peak_land3_pressure'] / BAR:.2f} bar, blow-by ~{PAPER['blowby_mass'] / GRAM:.3f} "
          f"g/cycle, ~{PAPER['blowby_fraction'] * 100.0:.1f} % of the trapped charge")


# ---------------------------------------------------------------------------
# Plots


def last_cycle(run):
    """(crank angle in deg 0..720 from time, rows) of the last simulated cycle."""
    cycles = len(run.summary)
    start, end = run.boundary_index(cycles - 1), run.boundary_index(cycles)
    rows = run.result[start:end + 1]
    angle = np.degrees(CRANK_SPEED * (rows["time"] - rows["time"][0]))
    return angle, rows


def decorate_crank_axis(axis, stroke_labels=True):
    """Crank-angle grid 0..720 deg with the stroke boundaries and names."""
    axis.set_xlim(0.0, CYCLE_DEGREES)
    axis.set_xticks(np.arange(0, 721, 90))
    axis.grid(True, alpha=0.35)
    for boundary in (180.0, 360.0, 540.0):
        axis.axvline(boundary, color="0.55", linewidth=0.8, zorder=0)
    for index in (1, 3):   # shade exhaust and compression lightly
        axis.axvspan(180.0 * index, 180.0 * (index + 1), color="0.5", alpha=0.08, linewidth=0)
    if stroke_labels:
        for index, name in enumerate(STROKES):
            axis.text(90.0 + 180.0 * index, 1.01, name, transform=axis.get_xaxis_transform(),
                      ha="center", va="bottom", fontsize=9, color="0.25")


def crank_axis_label(axis):
    axis.set_xlabel("crank angle [deg]   (0 = firing TDC, 360 = gas-exchange TDC)")


def plot_pressures(run, path, pyplot):
    angle, rows = last_cycle(run)
    figure, axis = pyplot.subplots(figsize=(10, 5.6), layout="constrained")
    cylinder_axis = axis.twinx()
    cylinder_axis.plot(angle, rows["p_cyl"] / BAR, color="0.45", linestyle="--", linewidth=1.2,
                       label="cylinder $p_{cyl}$ (right axis)")
    cylinder_axis.set_ylabel("cylinder pressure [bar]", color="0.35")
    cylinder_axis.tick_params(axis="y", colors="0.35")
    cylinder_axis.set_ylim(0.0, 1.1 * rows["p_cyl"].max() / BAR)
    axis.plot(angle, rows["land2.p"] / BAR, color="tab:red", linewidth=1.8,
              label="second land (between rings 1 and 2)")
    axis.plot(angle, rows["land3.p"] / BAR, color="tab:blue", linewidth=1.8,
              label="third land (between rings 2 and 3)")
    axis.plot(angle, rows["p_crankcase"] / BAR, color="tab:green", linewidth=1.2,
              label="crankcase")
    for key, color, name in (("peak_land2_pressure", "tab:red", "land 2"),
                             ("peak_land3_pressure", "tab:blue", "land 3")):
        axis.axhline(PAPER[key] / BAR, color=color, linestyle=":", linewidth=1.2,
                     label=f"paper's peak, {name}: {PAPER[key] / BAR:.2f} bar")
    top = max(rows["land2.p"].max(), PAPER["peak_land2_pressure"]) / BAR
    axis.set_ylim(0.0, 1.15 * top)
    axis.set_ylabel("land and crankcase pressure [bar]")
    # Keep the land curves above the secondary axis' line.
    axis.set_zorder(cylinder_axis.get_zorder() + 1)
    axis.patch.set_visible(False)
    decorate_crank_axis(axis)
    crank_axis_label(axis)
    handles = axis.get_legend_handles_labels()
    extra = cylinder_axis.get_legend_handles_labels()
    axis.legend(handles[0] + extra[0], handles[1] + extra[1], loc="upper right", fontsize=8.5,
                framealpha=0.9)
    figure.suptitle(f"Ring-pack pressures, cycle {len(run.summary)} "
                    f"(SK-MDF300, {ENGINE_SPEED_RPM:.0f} rpm, full load; cf. paper Fig. 10)")
    figure.savefig(path, dpi=130)
    pyplot.close(figure)


def plot_ring_lifts(run, path, pyplot):
    angle, rows = last_cycle(run)
    figure, axes = pyplot.subplots(3, 1, figsize=(10, 7), sharex=True, layout="constrained")
    names = {1: "ring 1 (top compression ring)", 2: "ring 2 (second compression ring)",
             3: "ring 3 (oil control ring)"}
    colors = {1: "tab:red", 2: "tab:blue", 3: "tab:purple"}
    for axis, ring in zip(axes, RINGS):
        axis.plot(angle, rows[f"ring{ring}.lift"], color=colors[ring], linewidth=1.6)
        axis.set_ylim(-0.08, 1.08)
        axis.set_yticks([0.0, 0.5, 1.0])
        axis.set_ylabel("lift z/c [-]")
        axis.text(0.01, 0.5, names[ring], transform=axis.transAxes, ha="left", va="center",
                  fontsize=9.5, bbox=dict(facecolor="white", edgecolor="0.7", alpha=0.9))
        decorate_crank_axis(axis, stroke_labels=(ring == 1))
        right = axis.secondary_yaxis("right")
        right.set_yticks([0.0, 1.0], labels=["lower flank", "upper flank"], fontsize=8)
    crank_axis_label(axes[-1])
    figure.suptitle(f"Normalised axial ring lift in the groove, cycle {len(run.summary)} "
                    "(0 = on the lower groove flank, 1 = on the upper; cf. paper Fig. 11)")
    figure.savefig(path, dpi=130)
    pyplot.close(figure)


def plot_flows(run, path, pyplot):
    angle, rows = last_cycle(run)
    figure, axes = pyplot.subplots(3, 1, figsize=(10, 9), sharex=True, layout="constrained")

    def curve(axis, name, label, **style):
        axis.plot(angle, rows[name] / GRAM_PER_SECOND, label=label, linewidth=1.4, **style)

    curve(axes[0], "ring1.mdot_gap", "ring 1 end gap", color="tab:red")
    curve(axes[0], "ring1.mdot_flank", "ring 1 lower flank (groove 1 to land 2)", color="tab:orange")
    curve(axes[0], "blowback.mdot", "blow-back (land 2 up past ring 1, shown positive)",
          color="tab:brown", linestyle="--")
    curve(axes[0], "crevice.mdot_return", "crevice return (groove 1 to cylinder, shown positive)",
          color="tab:olive", linestyle=":")
    curve(axes[1], "ring2.mdot_gap", "ring 2 end gap", color="tab:blue")
    curve(axes[1], "ring2.mdot_flank", "ring 2 lower flank (groove 2 to land 3)", color="tab:cyan")
    curve(axes[2], "ring3.mdot_gap", "ring 3 end gap", color="tab:purple")
    curve(axes[2], "ring3.mdot_flank", "ring 3 lower flank (groove 3 to crankcase)", color="tab:pink")
    curve(axes[2], "blowby.mdot", "blow-by into the crankcase", color="black", linestyle="--")
    titles = ("ring 1: cylinder / groove 1 to land 2", "ring 2: land 2 / groove 2 to land 3",
              "ring 3: land 3 / groove 3 to crankcase")
    for index, (axis, title) in enumerate(zip(axes, titles)):
        axis.axhline(0.0, color="0.3", linewidth=0.7)
        axis.set_ylabel("mass flow [g/s]")
        axis.set_title(title, fontsize=10, loc="left", pad=14 if index == 0 else 4)
        axis.legend(loc="upper right", fontsize=8, framealpha=0.9)
        decorate_crank_axis(axis, stroke_labels=(index == 0))
    crank_axis_label(axes[-1])
    figure.suptitle(f"Gas flows through the ring pack, cycle {len(run.summary)}, "
                    "positive = downward unless noted (cf. paper Fig. 12)")
    figure.savefig(path, dpi=130)
    pyplot.close(figure)


def plot_blowby_per_cycle(run, path, pyplot):
    from matplotlib.patches import Patch

    summary = run.summary
    cycles = np.array([row.cycle for row in summary])
    blowby = np.array([row.blowby_mass for row in summary]) / MILLIGRAM
    periodic = periodic_cycles(summary)
    figure, axis = pyplot.subplots(figsize=(9, 5), layout="constrained")
    colors = ["tab:blue" if row.cycle >= periodic[0].cycle else "0.65" for row in summary]
    axis.bar(cycles, blowby, color=colors, width=0.7)
    mean = run.mean("blowby_mass") / MILLIGRAM
    axis.axhline(mean, color="tab:blue", linestyle="--", linewidth=1.2,
                 label=f"mean of cycles {periodic[0].cycle}..{periodic[-1].cycle}: {mean:.3f} mg")
    trapped = run.mean("trapped_mass") / MILLIGRAM
    paper_fraction = PAPER["blowby_fraction"] * trapped
    axis.axhline(PAPER["blowby_mass"] / MILLIGRAM, color="tab:red", linestyle=":", linewidth=1.4,
                 label=f"paper: ~{PAPER['blowby_mass'] / GRAM:.3f} g/cycle")
    axis.axhline(paper_fraction, color="tab:red", linestyle="-.", linewidth=1.0,
                 label=f"paper: ~{PAPER['blowby_fraction'] * 100.0:.1f} % of the trapped charge "
                       f"(= {paper_fraction:.2f} mg with ours)")
    handles, labels = axis.get_legend_handles_labels()
    if len(summary) >= FIRST_PERIODIC_CYCLE:
        handles.append(Patch(facecolor="0.65"))
        labels.append(f"start-up cycles 1..{FIRST_PERIODIC_CYCLE - 1} (not in the mean)")
    axis.set_xticks(cycles)
    axis.set_xlabel("cycle")
    axis.set_ylabel("blow-by per cycle [mg]")
    axis.set_ylim(0.0, 1.45 * max(blowby.max(), paper_fraction, PAPER["blowby_mass"] / MILLIGRAM))
    percent = axis.secondary_yaxis("right", functions=(lambda mg: 100.0 * mg / trapped,
                                                       lambda pct: pct * trapped / 100.0))
    percent.set_ylabel(f"% of the trapped charge ({trapped / 1e3:.3f} g)")
    axis.grid(True, axis="y", alpha=0.35)
    axis.legend(handles, labels, loc="upper left", ncol=2, fontsize=8.5, framealpha=0.95)
    axis.set_title(f"Blow-by per cycle (blowby.per_cycle), SK-MDF300, {ENGINE_SPEED_RPM:.0f} rpm, "
                   "full load")
    figure.savefig(path, dpi=130)
    pyplot.close(figure)


def plot_film_friction(run, path, pyplot):
    angle, rows = last_cycle(run)
    figure, axes = pyplot.subplots(4, 1, figsize=(10, 10.5), sharex=True, layout="constrained",
                                   gridspec_kw={"height_ratios": [3.0, 3.0, 2.2, 1.1]})
    names = {1: "ring 1 (top, barrel face)", 2: "ring 2 (second, taper face)",
             3: "ring 3 (oil control ring)"}
    colors = {1: "tab:red", 2: "tab:blue", 3: "tab:purple"}
    film_axis, friction_axis, lift_axis, twist_axis = axes
    for ring in RINGS:
        film_axis.plot(angle, rows[f"ring{ring}.h_film"] / MICROMETRE, color=colors[ring],
                       linewidth=1.5, label=names[ring])
        friction_axis.plot(angle, rows[f"ring{ring}.F_friction"], color=colors[ring],
                           linewidth=1.3, label=names[ring])
        lift_axis.plot(angle, rows[f"ring{ring}.lift_ID"], color=colors[ring], linewidth=1.5,
                       label=f"ring {ring} inner edge (ID)")
        lift_axis.plot(angle, rows[f"ring{ring}.lift_OD"], color=colors[ring], linewidth=1.0,
                       linestyle="--", label=f"ring {ring} outer edge (OD)")
        twist_axis.plot(angle, np.degrees(rows[f"ring{ring}.twist"]), color=colors[ring],
                        linewidth=1.4, label=f"ring {ring}")
    film_axis.set_yscale("log")
    film_axis.set_ylabel("minimum film [um]")
    film_axis.legend(loc="lower right", fontsize=8, framealpha=0.9)
    film_axis.set_title("ring-liner oil film thickness (ring{i}.h_film)", fontsize=10, loc="left",
                        pad=14)
    friction_axis.plot(angle, rows["friction.F"], color="black", linewidth=1.6,
                       label="ring pack (friction.F)")
    friction_axis.axhline(0.0, color="0.3", linewidth=0.7)
    friction_axis.set_ylabel("friction force [N]")
    velocity_axis = friction_axis.twinx()
    velocity_axis.plot(angle, rows["piston.v"], color="0.55", linestyle=":", linewidth=1.2,
                       label="piston velocity (right axis)")
    velocity_axis.set_ylabel("piston velocity [m/s]", color="0.4")
    velocity_axis.tick_params(axis="y", colors="0.4")
    # Both axes symmetric about zero, with headroom for the legend above the curves.
    force_limit = 1.25 * np.abs(rows["friction.F"]).max()
    friction_axis.set_ylim(-force_limit, force_limit)
    velocity_limit = 1.8 * np.abs(rows["piston.v"]).max()
    velocity_axis.set_ylim(-velocity_limit, velocity_limit)
    # Keep the friction curves above the secondary axis' line.
    friction_axis.set_zorder(velocity_axis.get_zorder() + 1)
    friction_axis.patch.set_visible(False)
    handles = friction_axis.get_legend_handles_labels()
    extra = velocity_axis.get_legend_handles_labels()
    friction_axis.legend(handles[0] + extra[0], handles[1] + extra[1], loc="upper right",
                         fontsize=8, ncol=2, framealpha=0.9)
    fmep = run.summary[-1].friction_fmep
    friction_axis.set_title(f"friction force on the rings, up positive (ring{{i}}.F_friction); "
                            f"ring-pack FMEP {fmep / BAR:.3f} bar", fontsize=10, loc="left")
    lift_axis.set_ylim(-0.08, 1.5)    # headroom for the legend
    lift_axis.set_yticks([0.0, 0.5, 1.0])
    lift_axis.set_ylabel("edge lift z/c [-]")
    lift_axis.legend(loc="upper right", fontsize=7.5, ncol=3, framealpha=0.9)
    lift_axis.set_title("axial lift of the inner and outer ring edges in the groove "
                        "(ring{i}.lift_ID, lift_OD)", fontsize=10, loc="left")
    twist_axis.set_ylabel("twist [deg]")
    twist_axis.legend(loc="upper right", fontsize=7.5, ncol=3, framealpha=0.9)
    twist_axis.set_title("ring twist (ring{i}.twist, quasi-static moment balance; positive = inner edge up)",
                         fontsize=10, loc="left")
    span = max(float(np.abs(np.degrees(rows[f"ring{ring}.twist"])).max()) for ring in RINGS)
    if span == 0.0:
        twist_axis.set_ylim(-0.5, 0.5)
    for index, axis in enumerate(axes):
        decorate_crank_axis(axis, stroke_labels=(index == 0))
    crank_axis_label(axes[-1])
    figure.suptitle(f"Ring-liner lubrication and friction, cycle {len(run.summary)} "
                    f"(SK-MDF300, {ENGINE_SPEED_RPM:.0f} rpm, full load, liner "
                    f"{LINER_TEMPERATURE:.0f} K)")
    figure.savefig(path, dpi=130)
    pyplot.close(figure)


def write_plots(run, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as pyplot

    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    writers = (plot_pressures, plot_ring_lifts, plot_flows, plot_blowby_per_cycle,
               plot_film_friction)
    paths = []
    for name, writer in zip(PLOT_NAMES, writers):
        path = out_dir / name
        writer(run, path, pyplot)
        paths.append(path)
    return paths


# ---------------------------------------------------------------------------
# Entry points


def run(cycles=14, fmu_path=DEFAULT_FMU, out_dir=DEFAULT_OUT_DIR, step_degrees=1.0, verbose=True,
        parameters=None):
    """Simulate, summarise and plot; returns a ReferenceRun. Raises ReferenceRunError.
    `parameters` maps variable names to start values (e.g. a calibration file's set)."""
    per_cycle = samples_per_cycle(step_degrees)
    result = simulate(fmu_path, cycles, step_degrees, parameters)
    reference = ReferenceRun(result=result, summary=summarise_cycles(result, per_cycle),
                             samples_per_cycle=per_cycle, step_degrees=step_degrees, plots=[])
    if verbose:
        print_summary(reference)
    reference.plots = write_plots(reference, out_dir)
    if verbose:
        print("wrote:")
        for path in reference.plots:
            print(f"  {path}")
    return reference


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=20, help="cycles to simulate (default 20)")
    parser.add_argument("--fmu", type=pathlib.Path, default=DEFAULT_FMU,
                        help=f"FMU to run (default {DEFAULT_FMU})")
    parser.add_argument("--out", type=pathlib.Path, default=DEFAULT_OUT_DIR,
                        help=f"directory for the plots (default {DEFAULT_OUT_DIR})")
    parser.add_argument("--step-deg", type=float, default=1.0,
                        help="communication step in crank degrees, must divide 720 (default 1)")
    parser.add_argument("--parameters", type=pathlib.Path, default=None,
                        help="start values from a parameter file (JSON with a 'parameters' map, e.g. "
                             "examples/paper/calibrated.json)")
    arguments = parser.parse_args(argv)
    try:
        parameters = None if arguments.parameters is None else load_parameters(arguments.parameters)
        run(cycles=arguments.cycles, fmu_path=arguments.fmu, out_dir=arguments.out,
            step_degrees=arguments.step_deg, parameters=parameters)
    except ReferenceRunError as error:
        print(f"reference_run: error: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
