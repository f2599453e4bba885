"""How long the paper study's seven cases take, each run until periodic from the cold start
at the default tolerance, on a pool of worker processes as `study.py` runs them: from the
pool's creation (the workers' start and imports, the FMU's extraction and its first
instance's film tables included) to the last case's result. Prints the median wall time
of `--repeat` studies and, per case, the cycles it ran and its seconds inside the worker.

A benchmark, not a test: the figures depend on the machine and its load.

Usage: python examples/paper/study_speed.py [--workers 2] [--repeat 5] [--fmu PATH]
[--parameters examples/paper/calibrated.json]
"""
import argparse
import json
import pathlib
import statistics
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import runner  # noqa: E402
import study  # noqa: E402


def run_one(arguments):
    """One case in a worker: (key, cycles run, periodic, seconds in the worker)."""
    key, parameters, fmu_path, pressure = arguments
    start = time.perf_counter()
    run = runner.run_case(parameters, fmu_path=fmu_path, cylinder_pressure=pressure)
    return key, len(run.cycles), run.periodic, time.perf_counter() - start


def one_study(jobs, workers):
    """(wall seconds, results) of the cases on a fresh spawn pool."""
    start = time.perf_counter()
    with runner.worker_pool(workers) as pool:
        results = pool.map(run_one, jobs, chunksize=1)
    return time.perf_counter() - start, results


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--fmu", type=pathlib.Path, default=runner.DEFAULT_FMU)
    parser.add_argument("--parameters", type=pathlib.Path, default=study.DEFAULT_PARAMETERS)
    arguments = parser.parse_args(argv)
    base = json.loads(arguments.parameters.read_text())["parameters"]
    defaults = runner.start_values(arguments.fmu)
    pressure = runner.reference_pressure()
    jobs = [(key, study.case_parameters(key, base, defaults), str(arguments.fmu), pressure) for key in study.CASES]
    walls = []
    for _ in range(arguments.repeat):
        wall, results = one_study(jobs, arguments.workers)
        walls.append(wall)
    print(f"paper study, {len(jobs)} cases until periodic on {arguments.workers} workers: "
          f"median {statistics.median(walls):.2f} s over {len(walls)} runs "
          f"(min {min(walls):.2f}, max {max(walls):.2f})")
    cycles = sum(result[1] for result in results)
    inside = sum(result[3] for result in results)
    print(f"last run: {cycles} cycles, {inside:.2f} s inside the workers "
          f"({inside / cycles * 1e3:.1f} ms a cycle, the first case of each worker with its film tables)")
    for key, count, periodic, seconds in results:
        print(f"  {key:10s} {count:3d} cycles{'' if periodic else ' (not periodic)'}  {seconds:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
