"""Parameter sweep of RingPack: a full-factorial design over any parameters, one FMU
instance per case, cases in parallel processes, with a progress bar.

    python examples/sweep.py --set ring1.end_gap=0.20e-3,0.25e-3,0.30e-3 \
                             --set ring2.end_gap=0.3e-3,0.4e-3 --cycles 8

Each case runs the reference engine (SK-MDF300, 3600 rpm, full load, examples/
reference_engine.py) through fmpy exactly as examples/reference_run.py does (p_cyl with
its derivative at every 1-degree point) and reports the means over the periodic cycles
(4 on; the last cycle for shorter runs): blow-by per cycle and as % of the trapped mass,
peak land pressures, blow-back and crevice return. A case the FMU refuses (a parameter
out of range, a failed step) gets its error message instead of numbers; the others go on.
The table is printed and written as CSV (default examples/out/sweep.csv).
"""
import argparse
import csv
import itertools
import multiprocessing
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import reference_run  # noqa: E402

COLUMNS = [
    ("blowby_mg_per_cycle", "blow-by [mg/cycle]", lambda run: run.mean("blowby_mass") * 1e6),
    ("blowby_percent_trapped", "blow-by [% trapped]", lambda run: run.mean("blowby_fraction") * 100.0),
    ("land2_peak_bar", "land 2 peak [bar]", lambda run: run.mean("peak_land2_pressure") * 1e-5),
    ("land3_peak_bar", "land 3 peak [bar]", lambda run: run.mean("peak_land3_pressure") * 1e-5),
    ("blowback_mg_per_cycle", "blow-back [mg/cycle]", lambda run: run.mean("blowback_mass") * 1e6),
    ("crevice_mg_per_cycle", "crevice return [mg/cycle]", lambda run: run.mean("crevice_return_mass") * 1e6),
]


def parse_settings(settings):
    """`NAME=V1,V2,...` strings to an ordered {name: [values]}."""
    grid = {}
    for setting in settings:
        name, separator, values = setting.partition("=")
        if not separator or not name or not values:
            raise ValueError(f"--set wants NAME=V1,V2,... but got {setting!r}")
        try:
            grid[name.strip()] = [float(value) for value in values.split(",")]
        except ValueError as error:
            raise ValueError(f"--set {name}: {error}") from None
    return grid


def cases(grid):
    """The full-factorial design: one {name: value} per case."""
    names = list(grid)
    return [dict(zip(names, values)) for values in itertools.product(*(grid[name] for name in names))]


def run_case(arguments):
    """One case in a worker process: (index, parameters, results or error text)."""
    index, parameters, fmu_path, cycles = arguments
    try:
        result = reference_run.simulate(fmu_path, cycles, 1.0, parameters)
        summary = reference_run.summarise_cycles(result, reference_run.samples_per_cycle(1.0))
        run = reference_run.ReferenceRun(result=result, summary=summary,
                                         samples_per_cycle=reference_run.samples_per_cycle(1.0),
                                         step_degrees=1.0, plots=[])
        return index, parameters, {key: compute(run) for key, _, compute in COLUMNS}, None
    except Exception as error:  # the FMU's refusals arrive as exceptions from fmpy
        return index, parameters, None, str(error).splitlines()[0]


def progress(done, total, width=30):
    filled = int(width * done / total)
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} cases")
    sys.stderr.flush()
    if done == total:
        sys.stderr.write("\n")


def sweep(grid, cycles=8, fmu_path=reference_run.DEFAULT_FMU, workers=None, show_progress=True):
    """Run every case of the design; returns rows (parameters, results or None, error or None)
    in design order."""
    design = cases(grid)
    jobs = [(index, parameters, str(fmu_path), cycles) for index, parameters in enumerate(design)]
    rows = [None] * len(jobs)
    workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
    with multiprocessing.get_context("spawn").Pool(workers) as pool:
        for done, (index, parameters, results, error) in enumerate(pool.imap_unordered(run_case, jobs), 1):
            rows[index] = (parameters, results, error)
            if show_progress:
                progress(done, len(jobs))
    return rows


def write_csv(rows, names, path):
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(names + [key for key, _, _ in COLUMNS] + ["error"])
        for parameters, results, error in rows:
            values = [f"{results[key]:.6g}" for key, _, _ in COLUMNS] if results else [""] * len(COLUMNS)
            writer.writerow([f"{parameters[name]:.6g}" for name in names] + values + [error or ""])
    return path


def print_table(rows, names):
    headers = names + [label for _, label, _ in COLUMNS]
    widths = [max(len(header), 12) for header in headers]
    print("  ".join(header.rjust(width) for header, width in zip(headers, widths)))
    for parameters, results, error in rows:
        cells = [f"{parameters[name]:.6g}" for name in names]
        if results:
            cells += [f"{results[key]:.4f}" for key, _, _ in COLUMNS]
            print("  ".join(cell.rjust(width) for cell, width in zip(cells, widths)))
        else:
            print("  ".join(cell.rjust(width) for cell, width in zip(cells, widths)) + f"  refused: {error}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--set", action="append", default=[], metavar="NAME=V1,V2,...",
                        help="a parameter and its values (repeat for a full-factorial design)")
    parser.add_argument("--cycles", type=int, default=8)
    parser.add_argument("--workers", type=int, default=None, help="parallel processes (default: all cores)")
    parser.add_argument("--fmu", default=str(reference_run.DEFAULT_FMU))
    parser.add_argument("--out", default=str(ROOT / "examples" / "out" / "sweep.csv"))
    arguments = parser.parse_args(argv)
    try:
        grid = parse_settings(arguments.set)
    except ValueError as error:
        parser.error(str(error))
    if not grid:
        parser.error("give at least one --set NAME=V1,V2,...")
    if not pathlib.Path(arguments.fmu).is_file():
        parser.error(f"FMU not found: {arguments.fmu} (build it with `cargo run --release -p fmu-build`)")
    rows = sweep(grid, arguments.cycles, arguments.fmu, arguments.workers)
    names = list(grid)
    print_table(rows, names)
    print(f"wrote {write_csv(rows, names, arguments.out)}")
    return 0 if all(results for _, results, _ in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
