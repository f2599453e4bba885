"""Sweeps of RingPack over a design of cases, on one machine or a Dask cluster.

    python examples/sweep.py --vary ring1.end_gap=0.20e-3,0.30e-3 --vary speed_rpm=2000,3600
    python examples/sweep.py --design lhs --samples 200 --seed 1 \\
        --vary ring1.end_gap=0.20e-3:0.30e-3 --vary ring2.mass=0.008:0.012 --vary load=0.6:1.0
    python examples/sweep.py --design sobol --samples 256 --vary engine.bore=0.076:0.080 ...
    python examples/sweep.py --cases my_cases.csv --scheduler tcp://head-node:8786 --resume

A case sets any FMU parameter by its name and any of the operating levels `speed_rpm` (the
crank speed, rpm; the communication step stays one crank degree), `load` (the reference
cylinder pressure's rise above its lowest value, scaled: `p = p_min + load (p_ref - p_min)`;
the trace is the reference engine's over crank angle at every speed), `p_crankcase` (Pa) and
`T_liner` (K); what a case does not set stays at the reference (3600 rpm, full load, the
FMU's start values). Designs: the full factorial of `--vary NAME=V1,V2,...` (the default),
a Latin hypercube (`--design lhs`) or a scrambled Sobol sequence (`--design sobol`) over
`--vary NAME=LOW:HIGH` ranges (scipy.stats.qmc, seeded by `--seed`), or the rows of a CSV
whose header names the columns (`--cases`). `--fix NAME=VALUE` holds a value for every case.

Each case runs at 1-degree communication steps with the cylinder pressure given piecewise
linearly (value and slope at every point, as examples/reference_run.py does) until the pack
is periodic as in the paper study (examples/paper/runner.py: from `--min-cycles` on, blow-by
and both peak land pressures changed by less than `--tolerance` over each of the last two
cycles), or `--max-cycles`. A row per case: the case's values, whether it settled and after
how many cycles, the last cycle's blow-by (mg and % of the trapped mass), peak land
pressures, blow-back and crevice return, its status and, for a case the FMU refused or that
failed, the reason the FMU logged.

Cases run on Dask distributed: a LocalCluster of `--workers` processes (default: the cores)
or the cluster at `--scheduler ADDRESS`; `--serial` runs them in this process. Each worker
extracts the FMU once, into its Dask scratch directory (removed when the worker closes, and
by Dask at the next start after a crash); the FMU's bytes travel to the workers, so a remote
cluster needs no shared file system, only this script's Python packages. Each finished case
is appended to `--out` (CSV) at once and flushed, so a crash loses only the cases in
flight: `--resume` keeps the finished rows (checking that they are this design's cases) and
runs the rest. When all are done the file is rewritten in case order: a resumed run writes
the same bytes as an unbroken one. Numbers are written in Python's shortest round-trip form.
"""
import argparse
import csv
import dataclasses
import io
import itertools
import math
import os
import pathlib
import sys
import tempfile
import zipfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))
sys.path.insert(0, str(ROOT / "examples" / "paper"))

import reference_engine  # noqa: E402
import reference_run  # noqa: E402
import runner  # noqa: E402  (examples/paper: the periodicity test of the paper study)

DEFAULT_OUT = ROOT / "examples" / "out" / "sweep.csv"

# Operating levels a case may set besides the FMU's parameters, with the reference's values.
LEVELS = {
    "speed_rpm": reference_run.ENGINE_SPEED_RPM,
    "load": 1.0,
    "p_crankcase": reference_run.CRANKCASE_PRESSURE,
    "T_liner": reference_run.LINER_TEMPERATURE,
}
# Per-cycle metrics of a row, from the last cycle run.
METRICS = ["blowby_mg_per_cycle", "blowby_percent_trapped", "land2_peak_bar", "land3_peak_bar",
           "blowback_mg_per_cycle", "crevice_mg_per_cycle"]
TRACED = ["land2.p", "land3.p", "blowby.mass", "engine.trapped_mass", "blowback.per_cycle", "crevice.per_cycle"]
STEPS_PER_CYCLE = 720
PLUGIN_NAME = "ringpack-fmu"


class SweepError(Exception):
    """A design or an output file that cannot be used, with what is wrong."""


def reference_pressure():
    """The reference engine's cylinder pressure at every crank degree of a cycle (Pa)."""
    return tuple(float(p) for p in reference_engine.cylinder_pressure([float(k) for k in range(STEPS_PER_CYCLE + 1)]))


@dataclasses.dataclass(frozen=True)
class Settings:
    max_cycles: int = 30
    min_cycles: int = 8
    tolerance: float = 0.005
    # The cylinder pressure a load of 1 gives, at every degree (computed here, so that a
    # worker needs no trace file).
    pressure: tuple = dataclasses.field(default_factory=reference_pressure, repr=False)


@dataclasses.dataclass
class CycleFigures:
    """What the periodicity test reads of a cycle (SI units), and the traced outputs at its end."""
    blowby: float
    peak_land2_pressure: float
    peak_land3_pressure: float
    end: dict


# --------------------------------------------------------------------------------------
# Designs: a list of {name: value}, in case order.

def parse_assignments(texts, option):
    """`NAME=...` strings to an ordered {name: text}."""
    assignments = {}
    for text in texts:
        name, separator, value = text.partition("=")
        name = name.strip()
        if not separator or not name or not value.strip():
            raise SweepError(f"{option} wants NAME=... but got {text!r}")
        if name in assignments:
            raise SweepError(f"{option} {name} given twice")
        assignments[name] = value.strip()
    return assignments


def number(text, name):
    try:
        value = float(text)
    except ValueError:
        raise SweepError(f"{name}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise SweepError(f"{name}: {text!r} is not finite")
    return value


def full_factorial(levels):
    """Every combination of `levels` ({name: [values]}), the first name varying slowest."""
    names = list(levels)
    return [dict(zip(names, values)) for values in itertools.product(*(levels[name] for name in names))]


def sampled(kind, ranges, samples, seed):
    """`samples` cases over `ranges` ({name: (low, high)}) from a Latin hypercube (`lhs`) or
    a scrambled Sobol sequence (`sobol`), seeded."""
    from scipy.stats import qmc
    if samples < 1:
        raise SweepError(f"--samples must be at least 1, got {samples}")
    names = list(ranges)
    if kind == "lhs":
        unit = qmc.LatinHypercube(d=len(names), seed=seed).random(samples)
    else:
        if samples & (samples - 1):
            raise SweepError(f"a Sobol design keeps its balance only for a power of 2 samples, got {samples}")
        unit = qmc.Sobol(d=len(names), scramble=True, seed=seed).random(samples)
    lows = [ranges[name][0] for name in names]
    highs = [ranges[name][1] for name in names]
    points = qmc.scale(unit, lows, highs)
    return [{name: float(value) for name, value in zip(names, point)} for point in points]


def cases_from_csv(path):
    """The rows of a CSV whose header names the columns: one case a row."""
    try:
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
    except OSError as error:
        raise SweepError(f"cannot read the cases: {error}") from None
    if not rows or not rows[0]:
        raise SweepError(f"{path}: no header naming the cases' columns")
    names = [name.strip() for name in rows[0]]
    cases = []
    for line, row in enumerate(rows[1:], 2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) != len(names):
            raise SweepError(f"{path} line {line}: {len(row)} values for {len(names)} columns")
        cases.append({name: number(cell, f"{path} line {line}, {name}") for name, cell in zip(names, row)})
    if not cases:
        raise SweepError(f"{path}: no cases")
    return cases


def design(kind, vary, fix, samples=None, seed=None, cases_path=None):
    """The cases of a design (see the module docstring); `vary` and `fix` map names to the
    texts of their `--vary` and `--fix` options."""
    if kind == "csv":
        cases = cases_from_csv(cases_path)
    elif kind == "factorial":
        if not vary:
            raise SweepError("give at least one --vary NAME=V1,V2,...")
        levels = {name: [number(v, name) for v in text.split(",")] for name, text in vary.items()}
        cases = full_factorial(levels)
    elif kind in ("lhs", "sobol"):
        if not vary:
            raise SweepError(f"a {kind} design needs at least one --vary NAME=LOW:HIGH")
        ranges = {}
        for name, text in vary.items():
            low, separator, high = text.partition(":")
            if not separator:
                raise SweepError(f"--vary {name}: a {kind} design wants a range LOW:HIGH, got {text!r}")
            ranges[name] = (number(low, name), number(high, name))
            if not ranges[name][0] < ranges[name][1]:
                raise SweepError(f"--vary {name}: LOW must be below HIGH, got {text!r}")
        cases = sampled(kind, ranges, samples or 0, seed)
    else:
        raise SweepError(f"unknown design {kind!r}: factorial, lhs, sobol or csv")
    fixed = {name: number(text, name) for name, text in fix.items()}
    clash = sorted(set(fixed) & set(cases[0]))
    if clash:
        raise SweepError(f"{', '.join(clash)} both varied and fixed")
    return [{**case, **fixed} for case in cases]


def check_names(cases, parameters):
    """Every name a case sets is an operating level or one of the FMU's parameters."""
    unknown = sorted({name for case in cases for name in case} - set(LEVELS) - set(parameters))
    if unknown:
        raise SweepError(f"the FMU has no parameter named {', '.join(map(repr, unknown))}; besides its "
                         f"parameters a case may set the levels {', '.join(LEVELS)}")


# --------------------------------------------------------------------------------------
# One case.

def run_case(directory, index, case, settings):
    """Run case `index` on the FMU extracted in `directory`; returns its row (a dict)."""
    from ctypes import byref
    from fmpy import read_model_description
    import fmpy.logging
    from fmpy.logging import addLoggerProxy
    from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,
                           fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, calloc, free)

    levels = {name: case.get(name, default) for name, default in LEVELS.items()}
    parameters = {name: value for name, value in case.items() if name not in LEVELS}
    row = {"case": index, **case, "status": "", "periodic": "", "cycles": 0, **{m: "" for m in METRICS},
           "reason": ""}
    messages = []

    def log(_environment, _instance, status, _category, message):
        if status >= 2:  # warning, discard, error, fatal
            messages.append(message.decode("utf-8", "replace"))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(log)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))  # fmpy's C proxy formats the logger's printf arguments
    # The proxy holds one logger for the whole process, the last one given to it, and every
    # instance that fmpy's default callbacks made logs through it too: this one must outlive
    # the case, or the next message of any instance in the process calls a freed function (a
    # segmentation fault, found by tests/test_stepper.py after a serial sweep). It is kept
    # on fmpy's own module, which every process has once, until the next case replaces it.
    fmpy.logging.ringpack_sweep_callbacks = callbacks
    description = read_model_description(directory)
    references = {variable.name: variable.valueReference for variable in description.modelVariables}
    slave = FMU2Slave(guid=description.guid, unzipDirectory=directory,
                      modelIdentifier=description.coSimulation.modelIdentifier, instanceName=f"case{index}")
    omega = levels["speed_rpm"] * math.pi / 30.0
    step = math.radians(1.0) / omega if omega > 0 else math.nan
    lowest = min(settings.pressure)
    pressure = [lowest + levels["load"] * (p - lowest) for p in settings.pressure]
    stage = "initialization"
    try:
        slave.instantiate(callbacks=callbacks)
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.setReal([references["omega"], references["p_crankcase"], references["T_liner"]],
                      [omega, levels["p_crankcase"], levels["T_liner"]])
        for name, value in parameters.items():
            slave.setReal([references[name]], [value])
        slave.exitInitializationMode()
        if not omega > 0:
            raise SweepError(f"speed_rpm = {levels['speed_rpm']!r}: a sweep needs the crank turning")
        stage = "simulation"
        traced = [references[name] for name in TRACED]
        p_cyl = references["p_cyl"]
        cycles, time = [], 0.0
        start = dict(zip(TRACED, slave.getReal(traced)))
        stepper = reference_run.Stepper(slave, [p_cyl], traced[:2])
        slopes = [(pressure[k + 1] - pressure[k]) / step for k in range(STEPS_PER_CYCLE)]
        for cycle in range(1, settings.max_cycles + 1):
            peaks = [0.0, 0.0]
            for k in range(STEPS_PER_CYCLE):
                land2, land3 = stepper.step(time, step, (pressure[k],), (slopes[k],)).tolist()
                time = ((cycle - 1) * STEPS_PER_CYCLE + k + 1) * step
                peaks = [max(peaks[0], land2), max(peaks[1], land3)]
            end = dict(zip(TRACED, slave.getReal(traced)))
            cycles.append(CycleFigures(end["blowby.mass"] - start["blowby.mass"], max(peaks[0], start["land2.p"]),
                                       max(peaks[1], start["land3.p"]), end))
            start = end
            if runner.is_periodic(cycles, settings.min_cycles, settings.tolerance):
                break
        slave.terminate()
        last = cycles[-1]
        row.update(status="ok", periodic=runner.is_periodic(cycles, settings.min_cycles, settings.tolerance),
                   cycles=len(cycles))
        row.update(zip(METRICS, [
            last.blowby * 1e6,
            last.blowby / max(last.end["engine.trapped_mass"], 1e-300) * 100.0,
            last.peak_land2_pressure * 1e-5,
            last.peak_land3_pressure * 1e-5,
            last.end["blowback.per_cycle"] * 1e6,
            last.end["crevice.per_cycle"] * 1e6,
        ]))
    except Exception as error:  # fmpy raises plain Exceptions for the FMU's error statuses
        said = messages[-1] if messages else ""
        row.update(status="refused" if stage == "initialization" else "failed",
                   reason="; ".join(part for part in (said, str(error).splitlines()[0]) if part))
    finally:
        try:
            slave.freeInstance()
        except Exception:  # an instance that never came to be
            pass
    return row


def extract(fmu_bytes, directory):
    with zipfile.ZipFile(io.BytesIO(fmu_bytes)) as archive:
        archive.extractall(directory)


try:
    from distributed.diagnostics.plugin import WorkerPlugin
except ImportError:  # --serial works without Dask
    WorkerPlugin = object


class FMUOnWorker(WorkerPlugin):
    """The FMU extracted once per worker, into the worker's scratch directory."""
    name = PLUGIN_NAME

    def __init__(self, fmu_bytes):
        self.fmu_bytes = fmu_bytes
        self.directory = None

    def setup(self, worker):
        self.directory = tempfile.mkdtemp(prefix="ringpack-fmu-", dir=worker.local_directory)
        extract(self.fmu_bytes, self.directory)

    def teardown(self, worker):
        import shutil
        if self.directory:
            shutil.rmtree(self.directory, ignore_errors=True)


def run_on_worker(index, case, settings):
    from distributed import get_worker
    return run_case(get_worker().plugins[PLUGIN_NAME].directory, index, case, settings)


# --------------------------------------------------------------------------------------
# The output file.

def columns(cases):
    names = list(dict.fromkeys(name for case in cases for name in case))
    return ["case"] + names + ["status", "periodic", "cycles"] + METRICS + ["reason"]


def text(value):
    if isinstance(value, float):
        return repr(value)
    return str(value)


def finished_rows(path, header, cases):
    """The rows of a previous run's file that are finished cases of this design, by index."""
    try:
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
    except FileNotFoundError:
        return {}
    if not rows:
        return {}
    if rows[0] != header:
        raise SweepError(f"{path} has the columns {rows[0]}, this design {header}: not its file "
                         "(move it, or drop --resume to start afresh)")
    finished = {}
    for row in rows[1:]:
        if len(row) != len(header) or not row[header.index("status")]:
            continue  # cut off by the crash
        record = dict(zip(header, row))
        index = int(record["case"])
        if not 0 <= index < len(cases):
            raise SweepError(f"{path} holds case {index}; this design has {len(cases)}")
        for name, value in cases[index].items():
            written = record.get(name, "")
            if written == "" or float(written) != value:
                raise SweepError(f"{path}: case {index} has {name} = {written}, this design {value!r}: "
                                 "another design's file")
        finished[index] = row
    return finished


def write_rows(path, header, rows):
    """`rows` (lists of texts) under `header`, atomically."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(path.name + ".tmp")
    with open(temporary, "w", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(rows)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(temporary, path)


def sweep(cases, fmu_path=reference_run.DEFAULT_FMU, out=DEFAULT_OUT, settings=Settings(), resume=False,
          scheduler=None, workers=None, serial=False, progress=True):
    """Run every case not already in `out` (with `resume`), appending each row as it
    finishes; returns the rows in case order (lists of texts, under `columns(cases)`)."""
    from fmpy import read_model_description
    fmu_path = pathlib.Path(fmu_path)
    if not fmu_path.is_file():
        raise SweepError(f"FMU not found: {fmu_path} (build it with `cargo run --release -p fmu-build`)")
    parameters = {v.name for v in read_model_description(str(fmu_path)).modelVariables
                  if v.causality == "parameter"}
    check_names(cases, parameters)
    header = columns(cases)
    finished = finished_rows(out, header, cases) if resume else {}
    # The finished rows rewritten cleanly (a row the crash cut off is dropped), then appended to.
    write_rows(out, header, [finished[index] for index in sorted(finished)])
    pending = [index for index in range(len(cases)) if index not in finished]
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(cases), initial=len(finished), unit="case", desc="sweep", file=sys.stderr)
    with open(out, "a", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")

        def record(row):
            line = [text(row.get(name, "")) for name in header]
            writer.writerow(line)
            handle.flush()
            os.fsync(handle.fileno())
            finished[row["case"]] = line
            if bar:
                bar.update()

        if serial:
            with tempfile.TemporaryDirectory(prefix="ringpack-fmu-") as directory:
                extract(fmu_path.read_bytes(), directory)
                for index in pending:
                    record(run_case(directory, index, cases[index], settings))
        elif pending:
            run_distributed(cases, pending, fmu_path, settings, scheduler, workers, record)
    if bar:
        bar.close()
    rows = [finished[index] for index in range(len(cases))]
    write_rows(out, header, rows)
    return rows


def run_distributed(cases, pending, fmu_path, settings, scheduler, workers, record):
    import cloudpickle
    from distributed import Client, LocalCluster, as_completed
    # The tasks and the plugin travel by value: workers need this script's packages (fmpy,
    # Dask), not the script and examples/ on their path.
    for module in (sys.modules[__name__], runner):
        if module.__name__ != "__main__":  # __main__ travels by value anyway
            cloudpickle.register_pickle_by_value(module)
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        count = max(1, min(workers or os.cpu_count() or 1, len(pending)))
        cluster = LocalCluster(n_workers=count, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40)
        client = Client(cluster)
    try:
        client.register_plugin(FMUOnWorker(fmu_path.read_bytes()), name=PLUGIN_NAME)
        futures = [client.submit(run_on_worker, index, cases[index], settings, pure=False) for index in pending]
        for future in as_completed(futures):
            record(future.result())
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--design", choices=["factorial", "lhs", "sobol", "csv"], default=None,
                        help="factorial (the default), lhs, sobol, or csv with --cases")
    parser.add_argument("--vary", action="append", default=[], metavar="NAME=V1,V2,... | NAME=LOW:HIGH")
    parser.add_argument("--fix", action="append", default=[], metavar="NAME=VALUE")
    parser.add_argument("--samples", type=int, help="cases of an lhs or sobol design")
    parser.add_argument("--seed", type=int, default=0, help="seed of an lhs or sobol design (default 0)")
    parser.add_argument("--cases", help="a CSV of cases (implies --design csv)")
    parser.add_argument("--out", default=str(DEFAULT_OUT))
    parser.add_argument("--resume", action="store_true", help="keep the finished cases in --out")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    parser.add_argument("--workers", type=int, help="LocalCluster worker processes (default: the cores)")
    parser.add_argument("--serial", action="store_true", help="run the cases in this process, without Dask")
    parser.add_argument("--max-cycles", type=int, default=Settings.max_cycles)
    parser.add_argument("--min-cycles", type=int, default=Settings.min_cycles)
    parser.add_argument("--tolerance", type=float, default=Settings.tolerance)
    parser.add_argument("--fmu", default=str(reference_run.DEFAULT_FMU))
    parser.add_argument("--no-progress", action="store_true")
    arguments = parser.parse_args(argv)
    kind = arguments.design or ("csv" if arguments.cases else "factorial")
    try:
        if kind == "csv" and not arguments.cases:
            raise SweepError("--design csv needs --cases PATH")
        if arguments.max_cycles < 1 or arguments.min_cycles < 1:
            raise SweepError("--max-cycles and --min-cycles must be at least 1")
        cases = design(kind, parse_assignments(arguments.vary, "--vary"), parse_assignments(arguments.fix, "--fix"),
                       arguments.samples, arguments.seed, arguments.cases)
        settings = Settings(arguments.max_cycles, arguments.min_cycles, arguments.tolerance)
        rows = sweep(cases, arguments.fmu, arguments.out, settings, arguments.resume, arguments.scheduler,
                     arguments.workers, arguments.serial, not arguments.no_progress)
    except SweepError as error:
        parser.error(str(error))
    header = columns(cases)
    status = header.index("status")
    failed = [row for row in rows if row[status] != "ok"]
    print(f"{len(rows)} cases, {len(rows) - len(failed)} ran, {len(failed)} refused or failed; wrote {arguments.out}")
    for row in failed[:10]:
        print(f"  case {row[0]}: {row[status]}: {row[-1]}")
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main())
