"""The paper's sensitivity study (Hernandez-Comas et al., Lubricants 2021, 9, 25, Table 1) on
the calibrated ring data: the reference case and the six modifications, each run until the
ring pack is periodic, in parallel processes, with a progress bar. Writes into --out:

* results.json: per case the parameters, every cycle's metrics and the settled values;
* table.csv and table.md: peak land pressures, blow-by, groove flows, and the paper's
  number beside ours with the relative change and whether the direction agrees;
* REPORT.md: finding by finding, the paper's claim, our number, and agreement or the
  physical reason we do not agree;
* figures/*.png: the counterparts of the paper's Figs. 10-19 and a summary figure.

results.json holds everything the tables and the report are made of:
`python examples/paper/study.py --report-only` regenerates them from it (the test suite
checks that this gives the checked-in files byte for byte).

Usage: python examples/paper/study.py [--parameters examples/paper/calibrated.json]
[--out examples/paper] [--max-cycles 30] [--min-cycles 8] [--workers N] [--fmu PATH]
[--report-only]. scripts/paper.sh builds the FMU and runs it.
"""
import argparse
import csv
import io
import json
import math
import multiprocessing
import os
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import runner  # noqa: E402

BAR = 1.0e5
MILLIGRAM = 1.0e-6
DEFAULT_PARAMETERS = HERE / "calibrated.json"
DEFAULT_OUT = HERE

# The paper gives no twist angle for its modifications 5 and 6 (its Fig. 6 only shows the
# sense). 0.005 rad (0.29 deg) of static twist on both compression rings, positive = inner
# diameter up, is typical of a twisted ring.
TWIST = 0.005

# key: (label, how the case differs from the reference: factors and set values)
CASES = {
    "reference": ("Reference", {}, {}),
    "mod1": ("Modification 1: gap 1 -25 %, gap 2 +25 %", {"ring1.end_gap": 0.75, "ring2.end_gap": 1.25}, {}),
    "mod2": ("Modification 2: gap 1 +25 %", {"ring1.end_gap": 1.25}, {}),
    "mod3": ("Modification 3: gap 1 -25 %, gap 2 -25 %", {"ring1.end_gap": 0.75, "ring2.end_gap": 0.75}, {}),
    "mod4": ("Modification 4: mass of rings 1 and 2 +50 %", {"ring1.mass": 1.5, "ring2.mass": 1.5}, {}),
    "mod5": ("Modification 5: positive twist of rings 1 and 2", {},
             {"ring1.static_twist": TWIST, "ring2.static_twist": TWIST}),
    "mod6": ("Modification 6: negative twist of rings 1 and 2", {},
             {"ring1.static_twist": -TWIST, "ring2.static_twist": -TWIST}),
}

# Runs that test the report's account of what moves the second ring, not the paper's cases:
# the reference without boundary friction, and with a lighter second ring. Not in the
# tables; REPORT.md cites them.
DIAGNOSTICS = {
    "no_boundary_friction": ("Reference without boundary friction (contact.tau0 = contact.zeta = 0)", {},
                             {"contact.tau0": 0.0, "contact.zeta": 0.0}),
    "ring2_lighter": ("Reference with ring 2's mass -15 %", {"ring2.mass": 0.85}, {}),
}
RUNS = {**CASES, **DIAGNOSTICS}

# The starts every case is run from, to find each periodic state it has: cold (every
# volume at crankcase pressure, the rings seated), and with the cylinder pressure 20 %
# above or below the reference for the first three cycles. The tables and verdicts are the
# cold start's; REPORT.md lists every state and which starts reach it.
STARTS = {"cold": None, "kick_up": (1.2, 3), "kick_down": (0.8, 3)}
# Two starts have reached the same periodic state when the settled blow-by and both peak
# land pressures agree to this share (the study's numerical check moves them by 0.7 % at
# most).
STATE_TOLERANCE = 0.02

# A ring is taken as resting on a flank while it stays within this share of its clearance
# of it for SEATED_DEGREES in a row.
SEATED_SHARE = 0.1
SEATED_DEGREES = 30

# The paper's numbers (Section 3 and Table 1), as relative changes against its reference
# unless stated. quantity: one of the metric keys of `settled_metrics`.
PAPER = [
    # case, quantity, kind, value, text
    ("reference", "peak_land2_bar", "absolute", 3.89, "peak pressure at location 1 (second land) 3.89 bar"),
    ("reference", "peak_land3_bar", "absolute", 1.59, "peak pressure at location 2 (third land) 1.59 bar"),
    ("reference", "blowby_mg", "absolute", 1.0, "blow-by about 0.001 g per cycle"),
    ("reference", "blowby_percent", "at_least", 0.5, "at least 0.5 % of the trapped charge blows by"),
    ("mod1", "peak_land2_bar", "relative", -11.12, "peak pressure at location 1 -11.12 %"),
    ("mod1", "peak_land3_bar", "relative", 10.5, "peak pressure at location 2 +10.5 %"),
    ("mod2", "peak_land2_bar", "relative", 70.5, "peak pressure at location 1 6.63 bar, +70.5 %"),
    ("mod2", "peak_land3_bar", "relative", 38.2, "peak pressure at location 2 +38.2 %"),
    ("mod2", "ring1_leakage_mg", "relative", 5.12, "gas flow through groove 1 +5.12 %"),
    ("mod1", "ring1_leakage_mg", "relative", -8.5, "gas flow through groove 1 -4 to -13 % (mods 1 and 3)"),
    ("mod3", "ring1_leakage_mg", "relative", -8.5, "gas flow through groove 1 -4 to -13 % (mods 1 and 3)"),
    ("mod3", "peak_land2_bar", "below", 2.0, "pressure at location 1 below 2 bar all cycle"),
    ("mod3", "peak_land3_bar", "below", 2.0, "pressure at location 2 below 2 bar all cycle"),
    ("mod3", "blowby_mg", "relative", -37.0, "blow-by -37 %"),
    ("mod4", "peak_land2_bar", "relative", -7.0, "peak pressure at location 1 -7 %"),
    ("mod4", "peak_land3_bar", "relative", -7.38, "peak pressure at location 2 -7.38 %"),
    ("mod4", "blowby_mg", "up", None, "blow-by up"),
    ("mod5", "blowby_mg", "relative", -7.33, "blow-by -7.33e-5 g/cycle (-7.3 %)"),
    ("mod6", "blowby_mg", "relative", 16.08, "blow-by +1.61e-4 g/cycle (+16.08 %)"),
]

POSITION_WINDOW = 90   # degrees (samples) per window of the ring-position summary
# The numerical check: every case again with the other integrator (ROS34PW2, order 3) at
# this tolerance, against the default ROS2S at its default tolerance.
TIGHT_TOLERANCE = 1e-5
TIGHT_ORDER = 3

QUANTITIES = {  # key: (column header, unit)
    "peak_land2_bar": ("peak p location 1 (land 2)", "bar"),
    "peak_land3_bar": ("peak p location 2 (land 3)", "bar"),
    "blowby_mg": ("blow-by", "mg/cycle"),
    "blowby_percent": ("blow-by of trapped mass", "%"),
    "ring1_leakage_mg": ("gas past ring 1 into land 2", "mg/cycle"),
    "ring2_leakage_mg": ("gas past ring 2 into land 3", "mg/cycle"),
    "peak_ring1_leakage_gs": ("peak flow past ring 1", "g/s"),
    "groove1_inflow_mg": ("gas into groove 1", "mg/cycle"),
    "groove2_inflow_mg": ("gas into groove 2", "mg/cycle"),
    "groove3_inflow_mg": ("gas into groove 3", "mg/cycle"),
    "blowback_mg": ("blow-back", "mg/cycle"),
}


def case_parameters(key, base, defaults):
    """Start values of case `key`: the calibrated set `base` over the FMU's defaults, with
    the case's factors and set values applied."""
    _, factors, values = RUNS[key]
    parameters = dict(base)
    for name, factor in factors.items():
        value = base.get(name, defaults[name])
        if name.endswith(".mass") and value == 0.0:
            value = geometric_mass(name.split(".")[0], {**defaults, **base})
        parameters[name] = factor * value
    parameters.update(values)
    return parameters


def geometric_mass(ring, values):
    """A ring's mass from its geometry when its mass parameter is 0, as the FMU computes
    it (src/model/pack/constants.rs): rho pi (D - a) a h."""
    width, height = values[f"{ring}.radial_width"], values[f"{ring}.axial_height"]
    return values["contact.rho_ring"] * math.pi * (values["engine.bore"] - width) * width * height


def blowby_shares(cumulative):
    """Share of a cycle's blow-by in each POSITION_WINDOW-degree window, from the cumulative
    blow-by mass at the cycle's SAMPLES_PER_CYCLE + 1 one-degree points."""
    total = float(cumulative[-1] - cumulative[0])
    return [round(float(cumulative[start + POSITION_WINDOW] - cumulative[start]) / total, 4)
            for start in range(0, runner.SAMPLES_PER_CYCLE, POSITION_WINDOW)]


def ring_motion(lift):
    """How a ring moves over one cycle of 1-degree samples of its normalised lift (0 on the
    lower flank, 1 on the upper), from firing TDC: how often it crosses the middle of its
    groove (a ring that changes flank once each way crosses twice; more is flutter), and
    the first degree after firing TDC from which it rests on a flank (within SEATED_SHARE
    of its clearance for SEATED_DEGREES; None if it never does in the first half cycle)."""
    import numpy as np
    lift = np.asarray(lift)
    crossings = int(np.count_nonzero(np.diff((lift > 0.5).astype(int))))
    seated_from = None
    for start in range(0, len(lift) // 2):
        window = lift[start:start + SEATED_DEGREES]
        if np.all(window < SEATED_SHARE) or np.all(window > 1.0 - SEATED_SHARE):
            seated_from = start
            break
    return {"mid_groove_crossings": crossings, "seated_from_deg": seated_from}


def periodic_states(starts):
    """The distinct periodic states that `starts` (name -> {"periodic", "settled", ...}, in
    STARTS order) reach: each a dict of its settled figures (from the first periodic start
    that reached it), the periodic starts that reach it ("starts") and the starts that end
    within STATE_TOLERANCE of it without settling ("unsettled": the pack wanders about the
    state, as mod 3's cold start does with ring 2's intermittent flutter). A start that is
    not periodic and near no periodic state counts as a state of its own, marked so. The
    states are listed in the order their first start has in `starts`."""
    def near(figures, state):
        return all(abs(figures[key] / state[key] - 1.0) <= STATE_TOLERANCE
                   for key in ("blowby_mg", "peak_land2_bar", "peak_land3_bar"))

    def new_state(name, run):
        figures = run["settled"]
        return {"starts": [name], "unsettled": [], "periodic": run["periodic"], "first": order[name],
                "blowby_mg": figures["blowby_mg"], "peak_land2_bar": figures["peak_land2_bar"],
                "peak_land3_bar": figures["peak_land3_bar"],
                "ring2_crossings": run["ring2_motion"]["mid_groove_crossings"]}

    order = {name: position for position, name in enumerate(starts)}
    runs = [(name, run) for name, run in starts.items() if "error" not in run]
    states = []
    for name, run in runs:
        if not run["periodic"]:
            continue
        for state in states:
            if near(run["settled"], state):
                state["starts"].append(name)
                break
        else:
            states.append(new_state(name, run))
    for name, run in runs:
        if run["periodic"]:
            continue
        for state in states:
            if state["periodic"] and near(run["settled"], state):
                state["unsettled"].append(name)
                state["first"] = min(state["first"], order[name])
                break
        else:
            states.append(new_state(name, run))
    states.sort(key=lambda state: state["first"])
    return states


def settled_metrics(cycle):
    """The table's quantities from one cycle's metrics (runner.Cycle as a dict)."""
    return {
        "peak_land2_bar": cycle["peak_land2_pressure"] / BAR,
        "peak_land3_bar": cycle["peak_land3_pressure"] / BAR,
        "blowby_mg": cycle["blowby"] / MILLIGRAM,
        "blowby_percent": 100.0 * cycle["blowby_fraction"],
        "ring1_leakage_mg": cycle["ring_leakage"][0] / MILLIGRAM,
        "ring2_leakage_mg": cycle["ring_leakage"][1] / MILLIGRAM,
        # Across ring 2's face while it collapses (part of its leakage; none before the face leak).
        "ring2_face_mg": cycle.get("face_leakage", [0.0] * 3)[1] / MILLIGRAM,
        "peak_ring1_leakage_gs": cycle["peak_ring_leakage"][0] * 1e3,
        "groove1_inflow_mg": cycle["groove_inflow"][0] / MILLIGRAM,
        "groove2_inflow_mg": cycle["groove_inflow"][1] / MILLIGRAM,
        "groove3_inflow_mg": cycle["groove_inflow"][2] / MILLIGRAM,
        "blowback_mg": cycle["blowback"] / MILLIGRAM,
    }


# ---------------------------------------------------------------------------------------
# Running


def run_one(arguments):
    """One run in a worker process: (job, record or None, error text or None, trace or
    None); progress goes to `queue` as (job, cycles so far), and (job, None) at the end."""
    job, parameters, fmu_path, max_cycles, min_cycles, queue, pressure = arguments
    key = job[0]
    try:
        run = runner.run_case(parameters, fmu_path=fmu_path, max_cycles=max_cycles, min_cycles=min_cycles,
                              progress=lambda cycle: queue.put((job, cycle)), pressure_kick=STARTS.get(job[1]),
                              cylinder_pressure=pressure)
    except runner.RunnerError as error:
        queue.put((job, None))
        return job, None, str(error).splitlines()[0], None
    queue.put((job, None))
    windows = range(0, runner.SAMPLES_PER_CYCLE, POSITION_WINDOW)
    last_cycle = slice(-runner.SAMPLES_PER_CYCLE, None)
    record = {
        "label": RUNS[key][0],
        "ring2_motion": ring_motion(run.trace["ring2.lift"][last_cycle]),
        "peak_piston_deceleration": float(-run.trace["piston.a"][last_cycle].min()),
        "parameters": parameters,
        "periodic": run.periodic,
        "cycles": [cycle.__dict__ for cycle in run.cycles],
        # Mean relative position of each ring and its inner and outer edge per 90-degree
        # window of the last cycle (0 = on the lower flank, 1 = on the upper).
        "positions": {f"ring{ring}.{edge}": [round(float(run.trace[f"ring{ring}.{edge}"][start:start + POSITION_WINDOW]
                                                         .mean()), 3) for start in windows]
                      for ring in (1, 2, 3) for edge in ("lift", "lift_ID", "lift_OD")},
        # Share of the last cycle's blow-by in each 90-degree window, from the cumulative
        # blow-by mass at the window's ends (exact, not from sampled flows).
        "blowby_share_by_window": blowby_shares(run.trace["blowby.mass"]),
    }
    return job, record, None, {name: values.tolist() for name, values in run.trace.items()}


def progress_bar(done_cycles, finished, total_cases, budget, width=32):
    """One line: cycles run against the worst-case budget, and finished cases."""
    filled = min(width, int(width * done_cycles / budget))
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {finished}/{total_cases} runs, "
                     f"{done_cycles} cycles")
    sys.stderr.flush()


def run_study(base, fmu_path=runner.DEFAULT_FMU, max_cycles=30, min_cycles=8, workers=None, show_progress=True):
    """Every case, at the default tolerance and again at TIGHT_TOLERANCE (the numerical
    check), and the DIAGNOSTICS runs; returns (cases, traces, diagnostics): cases[key] a
    JSON-able record (or {"error": text}) with the tight run's settled cycle under "tight",
    traces[key] the last cycle's samples at the default tolerance, diagnostics[key] each
    diagnostic run's settled figures and second-ring motion."""
    defaults = runner.start_values(fmu_path)
    context = multiprocessing.get_context("spawn")
    manager = context.Manager()
    queue = manager.Queue()
    tight = {"solver.order": TIGHT_ORDER, "solver.relative_tolerance": TIGHT_TOLERANCE,
             "solver.absolute_tolerance_factor": TIGHT_TOLERANCE}
    pressure = runner.reference_pressure()
    jobs = []
    for key in RUNS:
        parameters = case_parameters(key, base, defaults)
        jobs.append(((key, "default"), parameters, str(fmu_path), max_cycles, min_cycles, queue, pressure))
        if key in CASES:
            jobs.append(((key, "tight"), {**parameters, **tight}, str(fmu_path), max_cycles, min_cycles, queue,
                         pressure))
            for start in STARTS:
                if STARTS[start] is not None:
                    jobs.append(((key, start), parameters, str(fmu_path), max_cycles, min_cycles, queue, pressure))
    workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
    cycles_done, finished = {}, 0
    with runner.worker_pool(workers) as pool:
        pending = pool.map_async(run_one, jobs)
        while finished < len(jobs):
            job, cycle = queue.get()
            if cycle is None:
                finished += 1
            else:
                cycles_done[job] = cycle
            if show_progress:
                progress_bar(sum(cycles_done.values()), finished, len(jobs), max_cycles * len(jobs))
        runs = {job: (record, error, trace) for job, record, error, trace in pending.get()}
    manager.shutdown()
    if show_progress:
        sys.stderr.write("\n")
    results, traces = {}, {}
    for key in CASES:
        record, error, trace = runs[(key, "default")]
        if record is None:
            results[key] = {"label": CASES[key][0], "error": error}
            continue
        tight_record, tight_error, _ = runs[(key, "tight")]
        record["tight"] = ({"error": tight_error} if tight_record is None else
                           {"relative_tolerance": TIGHT_TOLERANCE, "periodic": tight_record["periodic"],
                            "cycle_count": len(tight_record["cycles"]), "settled": tight_record["cycles"][-1]})
        starts = {}
        for start in STARTS:
            start_record, start_error, _ = runs[(key, "default" if STARTS[start] is None else start)]
            starts[start] = ({"error": start_error} if start_record is None else
                             {"periodic": start_record["periodic"], "cycle_count": len(start_record["cycles"]),
                              "settled": settled_metrics(start_record["cycles"][-1]),
                              "ring2_motion": start_record["ring2_motion"]})
        record["starts"] = starts
        results[key] = record
        traces[key] = trace
    diagnostics = {}
    for key in DIAGNOSTICS:
        record, error, _ = runs[(key, "default")]
        diagnostics[key] = ({"label": DIAGNOSTICS[key][0], "error": error} if record is None else
                            {"label": record["label"], "periodic": record["periodic"],
                             "cycle_count": len(record["cycles"]), "settled": settled_metrics(record["cycles"][-1]),
                             "ring2_motion": record["ring2_motion"]})
    return results, traces, diagnostics


# ---------------------------------------------------------------------------------------
# Tables and report (pure functions of results.json)


def relative_percent(value, reference):
    return 100.0 * (value / reference - 1.0)


def comparisons(results):
    """One row per paper finding: the paper's number, ours, and the verdict."""
    results = results["cases"]
    reference = settled_metrics(results["reference"]["cycles"][-1])
    rows = []
    for key, quantity, kind, paper, text in PAPER:
        ours = settled_metrics(results[key]["cycles"][-1])[quantity]
        change = None if key == "reference" else relative_percent(ours, reference[quantity])
        if kind == "absolute":
            error = relative_percent(ours, paper)
            verdict = "agrees (within 10 %)" if abs(error) <= 10.0 else f"off by {error:+.0f} %"
        elif kind == "at_least":
            verdict = "agrees" if ours >= paper else "disagrees: below"
        elif kind == "below":
            verdict = "agrees" if ours < paper else "disagrees: above"
        elif kind == "up":
            verdict = "direction agrees" if change > 0 else "direction disagrees"
        else:
            same_sign = (change > 0) == (paper > 0)
            if abs(change) < 1.0:
                verdict = "disagrees: no change (< 1 %)"
            elif same_sign:
                verdict = "direction agrees" + (", size within a factor 2" if 0.5 <= change / paper <= 2.0 else "")
            else:
                verdict = "direction disagrees"
        rows.append({"case": key, "quantity": quantity, "kind": kind, "paper": paper, "paper_text": text,
                     "ours": ours, "change_percent": change, "verdict": verdict})
    return rows


def format_number(value, digits=3):
    return "" if value is None else f"{value:.{digits}g}"


def case_table(results):
    """Rows of settled values per case: label, periodic, cycles and every quantity."""
    results = results["cases"]
    reference = settled_metrics(results["reference"]["cycles"][-1])
    rows = []
    for key in CASES:
        record = results[key]
        if "error" in record:
            rows.append({"case": key, "label": record["label"], "error": record["error"]})
            continue
        metrics = settled_metrics(record["cycles"][-1])
        rows.append({"case": key, "label": record["label"], "periodic": record["periodic"],
                     "cycles": len(record["cycles"]), **metrics,
                     **{f"{name}_change_percent": (None if key == "reference"
                                                   else relative_percent(metrics[name], reference[name]))
                        for name in QUANTITIES}})
    return rows


def table_csv(results):
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["case", "quantity", "unit", "ours", "change vs reference (%)", "paper", "paper's finding",
                     "verdict"])
    findings = {(row["case"], row["quantity"]): row for row in comparisons(results)}
    for row in case_table(results):
        for quantity, (_, unit) in QUANTITIES.items():
            finding = findings.get((row["case"], quantity))
            writer.writerow([row["case"], quantity, unit, format_number(row.get(quantity), 5),
                             format_number(row.get(f"{quantity}_change_percent"), 4),
                             "" if finding is None else format_number(finding["paper"], 4),
                             "" if finding is None else finding["paper_text"],
                             "" if finding is None else finding["verdict"]])
    return buffer.getvalue()


def table_markdown(results):
    lines = ["| case | periodic after | peak p loc. 1 (bar) | peak p loc. 2 (bar) | blow-by (mg/cycle) | "
             "blow-by (% trapped) | past ring 1 (mg/cycle) | peak past ring 1 (g/s) | into groove 1 (mg/cycle) | "
             "blow-back (mg/cycle) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for row in case_table(results):
        if "error" in row:
            lines.append(f"| {row['label']} | failed: {row['error']} | | | | | | | | |")
            continue

        def cell(name, digits=3):
            change = row[f"{name}_change_percent"]
            text = f"{row[name]:.{digits}f}"
            return text if change is None else f"{text} ({change:+.1f} %)"
        periodic = f"{row['cycles']} cycles" if row["periodic"] else f"not periodic in {row['cycles']}"
        lines.append(f"| {row['label']} | {periodic} | {cell('peak_land2_bar')} | {cell('peak_land3_bar')} | "
                     f"{cell('blowby_mg', 4)} | {row['blowby_percent']:.3f} | {cell('ring1_leakage_mg', 2)} | "
                     f"{cell('peak_ring1_leakage_gs', 3)} | {cell('groove1_inflow_mg', 2)} | {cell('blowback_mg', 3)} |")
    lines += ["", "| case | quantity | paper | ours | change vs reference | verdict |", "|---|---|---|---|---|---|"]
    for row in comparisons(results):
        header, unit = QUANTITIES[row["quantity"]]
        change = "" if row["change_percent"] is None else f"{row['change_percent']:+.1f} %"
        lines.append(f"| {row['case']} | {header} | {row['paper_text']} | {row['ours']:.4g} {unit} | {change} | "
                     f"{row['verdict']} |")
    return "\n".join(lines) + "\n"


def write_outputs(results, out_dir, report_text):
    """results.json, table.csv, table.md and REPORT.md in `out_dir`; returns their paths."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = {
        "results.json": results_json(results),
        "table.csv": table_csv(results),
        "table.md": table_markdown(results),
        "REPORT.md": report_text,
    }
    paths = []
    for name, text in files.items():
        path = out_dir / name
        path.write_text(text)
        paths.append(path)
    return paths


def results_json(results):
    return json.dumps(results, indent=1, sort_keys=True) + "\n"


def main(argv=None):
    import report

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--parameters", type=pathlib.Path, default=DEFAULT_PARAMETERS,
                        help="calibration file whose parameter set the cases start from")
    parser.add_argument("--out", type=pathlib.Path, default=DEFAULT_OUT)
    parser.add_argument("--fmu", type=pathlib.Path, default=runner.DEFAULT_FMU)
    parser.add_argument("--max-cycles", type=int, default=30)
    parser.add_argument("--min-cycles", type=int, default=8)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--report-only", action="store_true",
                        help="regenerate the tables and REPORT.md from OUT/results.json")
    arguments = parser.parse_args(argv)
    if arguments.report_only:
        results = json.loads((arguments.out / "results.json").read_text())
    else:
        calibration = json.loads(arguments.parameters.read_text())
        cases, traces, diagnostics = run_study(calibration["parameters"], arguments.fmu, arguments.max_cycles,
                                               arguments.min_cycles, arguments.workers)
        failed = {key: record["error"] for key, record in cases.items() if "error" in record}
        if failed:
            for key, error in failed.items():
                print(f"{key} failed: {error}")
            return 1
        results = {"calibration": calibration, "twist": TWIST, "max_cycles": arguments.max_cycles,
                   "min_cycles": arguments.min_cycles, "cases": cases, "diagnostics": diagnostics}
        # Through JSON and back, so that the report is made of exactly what results.json
        # holds (key order included) and --report-only gives the same files.
        results = json.loads(results_json(results))
        import figures
        figure_cases = {key: figures_case(key, cases[key], traces[key]) for key in CASES}
        for path in figures.write_figures(figure_cases, arguments.out / "figures"):
            print(f"wrote {path}")
    for path in write_outputs(results, arguments.out, report.render(results)):
        print(f"wrote {path}")
    print(table_markdown(results))
    return 0


class FigureCase:
    """What examples/paper/figures.py takes for one case."""

    def __init__(self, label, trace, blowby_per_cycle, blowby_history, paper_blowby):
        self.label, self.trace = label, trace
        self.blowby_per_cycle, self.blowby_history, self.paper_blowby = blowby_per_cycle, blowby_history, paper_blowby


PAPER_BLOWBY = {"reference": 1.0e-6, "mod3": 0.63e-6, "mod5": 1.0e-6 - 7.33e-8, "mod6": 1.0e-6 + 1.61e-7}


def figures_case(key, record, trace):
    import numpy as np
    history = [cycle["blowby"] for cycle in record["cycles"]]
    return FigureCase(record["label"], {name: np.asarray(values) for name, values in trace.items()},
                      history[-1], history, PAPER_BLOWBY.get(key))


if __name__ == "__main__":
    sys.exit(main())
