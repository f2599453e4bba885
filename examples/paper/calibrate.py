"""Calibrate the ring data the paper does not give so that the reference case matches its
three published numbers, and save the calibrated parameter set.

Hernandez-Comas et al. (Lubricants 2021, 9, 25) report, for the SK-MDF300 at 3600 rpm, a
peak second-land pressure of 3.89 bar (their location 1), a peak third-land pressure of
1.59 bar (location 2) and a blow-by of about 0.001 g per cycle, but not the ring data behind
them. This script fits the data that decide those numbers and that the paper leaves out:

* the end-gap depth of each ring (the radial extent of the gas path through the closed end
  gap: flow area = closed gap x depth), between 0.05 mm and the ring's radial width;
* the second- and third-land volumes, 0.15-1.2 cm3 (pi D x land height x land-liner
  clearance, with chamfers, for a 78 mm bore: a 3.5 mm land with 0.175 mm of radial
  clearance holds 0.15 cm3);
* the three groove-back volumes, 0.1-0.6 cm3 (pi D x ring height x the groove depth behind
  the ring).

Every other value keeps its default (MODEL.md 4). The fit is a bounded least-squares
problem in the logarithms of the parameters relative to their defaults: three target
residuals `ln(ours / paper)`, plus a weak pull of every parameter towards its default
(weight PRIOR_WEIGHT per e-fold), which makes the answer the smallest change from the
defaults that meets the targets (three targets cannot fix eight parameters alone). A
target's residual grows STEEPNESS times faster beyond THRESHOLD, so that the fit spreads its
misses over the three targets rather than leaving one of them far out. Each
evaluation runs the reference case until the ring pack is periodic (runner.py); the
forward-difference Jacobian's runs go to a process pool.

Usage: python examples/paper/calibrate.py [--out examples/paper/calibrated.json]
[--fmu PATH] [--workers N]. Prints every evaluation and the fit, and writes the parameter
set as JSON ({"parameters": {name: value}, ...}); examples/paper/study.py and
examples/reference_run.py take it with --parameters.
"""
import argparse
import json
import math
import os
import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import runner  # noqa: E402

BAR = 1.0e5
MILLIGRAM = 1.0e-6
TARGETS = {  # paper value, our metric
    "peak_land2_pressure": 3.89 * BAR,
    "peak_land3_pressure": 1.59 * BAR,
    "blowby": 1.0 * MILLIGRAM,
}
TARGET_TOLERANCE = 0.10          # the 10 %
PRIOR_WEIGHT = 0.02              # residual per e-fold away from the default
DIFFERENCE_STEP = 0.05           # forward-difference step in ln(parameter)
THRESHOLD = 0.05                 # beyond it a target's residual is steeper (see above)
STEEPNESS = 10.0
DEFAULT_OUT = HERE / "calibrated.json"


def fitted_parameters(defaults):
    """(name, default, lower, upper) of every fitted parameter (SI units)."""
    rows = []
    for ring in (1, 2, 3):
        rows.append((f"ring{ring}.gap_depth", defaults[f"ring{ring}.gap_depth"], 0.05e-3,
                     defaults[f"ring{ring}.radial_width"]))
    for land in (2, 3):
        rows.append((f"land{land}.volume", defaults[f"land{land}.volume"], 0.15e-6, 1.2e-6))
    for groove in (1, 2, 3):
        rows.append((f"groove{groove}.volume", defaults[f"groove{groove}.volume"], 0.1e-6, 0.6e-6))
    return rows


def parameters_at(x, rows):
    return {name: default * math.exp(value) for value, (name, default, _, _) in zip(x, rows)}


def evaluate(arguments):
    """Target residuals and the settled metrics of the reference case at `parameters`."""
    parameters, fmu_path = arguments
    run = runner.run_case(parameters, fmu_path=fmu_path)
    settled = run.settled
    metrics = {name: getattr(settled, name) for name in TARGETS}
    residuals = [shaped(math.log(metrics[name] / target)) for name, target in TARGETS.items()]
    return residuals, metrics, run.periodic, len(run.cycles)


def shaped(residual):
    """`residual`, (STEEPNESS) times steeper beyond +-THRESHOLD: continuous and monotone."""
    excess = max(abs(residual) - THRESHOLD, 0.0)
    return residual + math.copysign((STEEPNESS - 1.0) * excess, residual)


class Problem:
    """Residuals and their forward-difference Jacobian, with the runs of each Jacobian in
    parallel and every evaluation printed."""

    def __init__(self, rows, fmu_path, pool, verbose=True):
        self.rows, self.fmu_path, self.pool, self.verbose = rows, fmu_path, pool, verbose
        self.cache = {}
        self.evaluations = 0

    def targets(self, points):
        missing = [x for x in points if tuple(x) not in self.cache]
        jobs = [(parameters_at(x, self.rows), str(self.fmu_path)) for x in missing]
        for x, result in zip(missing, self.pool.map(evaluate, jobs)):
            self.cache[tuple(x)] = result
            self.evaluations += 1
            if self.verbose:
                self.report(x, result)
        return [self.cache[tuple(x)] for x in points]

    def report(self, x, result):
        residuals, metrics, periodic, cycles = result
        values = " ".join(f"{name.split('.')[0]}.{name.split('.')[1][:5]}="
                          f"{value * (1e6 if 'volume' in name else 1e3):.3f}"
                          for name, value in parameters_at(x, self.rows).items())
        print(f"  run {self.evaluations:3d}: land2 {metrics['peak_land2_pressure'] / BAR:.3f} bar, "
              f"land3 {metrics['peak_land3_pressure'] / BAR:.3f} bar, blow-by "
              f"{metrics['blowby'] / MILLIGRAM:.4f} mg ({cycles} cycles{'' if periodic else ', not periodic'})"
              f"  [{values}]", flush=True)

    def prior(self, x):
        return PRIOR_WEIGHT * np.asarray(x)

    def residuals(self, x):
        (targets, _, _, _), = self.targets([np.asarray(x)])
        return np.concatenate([targets, self.prior(x)])

    def jacobian(self, x):
        x = np.asarray(x, dtype=float)
        points = [x] + [x + DIFFERENCE_STEP * np.eye(x.size)[j] for j in range(x.size)]
        results = self.targets(points)
        base = np.array(results[0][0])
        columns = [(np.array(result[0]) - base) / DIFFERENCE_STEP for result in results[1:]]
        return np.vstack([np.column_stack(columns), PRIOR_WEIGHT * np.eye(x.size)])


def calibrate(fmu_path=runner.DEFAULT_FMU, workers=None, verbose=True, start=None):
    """Fit from the defaults, or from the parameter set `start` (a dict); returns the
    calibration record (parameters, targets, achieved, fit details)."""
    from scipy.optimize import least_squares

    defaults = runner.start_values(fmu_path)
    rows = fitted_parameters(defaults)
    lower = np.array([math.log(low / default) for _, default, low, _ in rows])
    upper = np.array([math.log(high / default) for _, default, _, high in rows])
    workers = max(1, min(workers or os.cpu_count() or 1, len(rows) + 1))
    with runner.worker_pool(workers) as pool:
        problem = Problem(rows, fmu_path, pool, verbose)
        x0 = np.array([math.log((start or {}).get(name, default) / default) for name, default, _, _ in rows])
        x0 = np.clip(x0, lower, upper)
        fit = least_squares(problem.residuals, x0, jac=problem.jacobian,
                            bounds=(lower, upper), method="trf", x_scale=1.0,
                            xtol=1e-3, ftol=1e-4, max_nfev=40)
        (_, achieved, periodic, cycles), = problem.targets([fit.x])
    parameters = parameters_at(fit.x, rows)
    record = {
        "description": "RingPack ring data calibrated to Hernandez-Comas et al., Lubricants 2021, 9, 25 "
                       "(reference case: peak land pressures 3.89 and 1.59 bar, blow-by 0.001 g/cycle); "
                       "written by examples/paper/calibrate.py",
        "parameters": {name: float(f"{value:.6g}") for name, value in parameters.items()},
        "defaults": {name: default for name, default, _, _ in rows},
        "bounds": {name: [low, high] for name, _, low, high in rows},
        "targets": TARGETS,
        "achieved": achieved,
        "relative_error": {name: achieved[name] / target - 1.0 for name, target in TARGETS.items()},
        "periodic": periodic,
        "cycles": cycles,
        "runs": problem.evaluations,
        "optimiser": f"scipy.optimize.least_squares (trf), status {fit.status}: {fit.message}",
    }
    return record


def print_fit(record):
    print("calibrated ring data (default -> fitted):")
    for name, value in record["parameters"].items():
        default = record["defaults"][name]
        scale, unit = (1e6, "cm3") if "volume" in name else (1e3, "mm")
        print(f"  {name:18s} {default * scale:7.3f} -> {value * scale:7.3f} {unit}  ({value / default - 1.0:+.1%})")
    print("targets (paper -> ours):")
    for name, target in record["targets"].items():
        scale, unit = (1 / BAR, "bar") if "pressure" in name else (1 / MILLIGRAM, "mg/cycle")
        print(f"  {name:22s} {target * scale:7.3f} -> {record['achieved'][name] * scale:7.3f} {unit} "
              f"({record['relative_error'][name]:+.1%})")
    print(f"{record['runs']} runs; {record['optimiser']}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=DEFAULT_OUT)
    parser.add_argument("--fmu", type=pathlib.Path, default=runner.DEFAULT_FMU)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--start", type=pathlib.Path, default=None,
                        help="start from the parameter set of this calibration file")
    arguments = parser.parse_args(argv)
    start = runner.reference_run.load_parameters(arguments.start) if arguments.start else None
    record = calibrate(arguments.fmu, arguments.workers, start=start)
    print_fit(record)
    arguments.out.write_text(json.dumps(record, indent=2) + "\n")
    print(f"wrote {arguments.out}")
    misses = [name for name, error in record["relative_error"].items() if abs(error) > TARGET_TOLERANCE]
    if misses:
        print(f"targets missed by more than {TARGET_TOLERANCE:.0%}: {', '.join(misses)}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
