"""Counterparts of Figs. 10-19 of Hernandez-Comas et al., Lubricants 2021, 9, 25.

The paper studies the ring pack of the SOKAN SK-MDF300 diesel at 3600 rpm: the
reference ring pack (Section 3.1, Figs. 10-12) and the six modifications of its
Table 1 (gaps, Figs. 13-15; ring mass, Figs. 16-17; twist, Fig. 18), and the
blow-by of every case (Fig. 19). This module draws the same figures from
RingPack traces of the last simulated cycle of each case:

    import figures
    paths = figures.write_figures(cases, out_dir)

`cases` maps the keys of CASE_KEYS ("reference", "mod1", ... "mod6") to objects
with the attributes of `Case` (below): label, trace, blowby_per_cycle,
blowby_history and paper_blowby. The trace holds 1-D arrays over one cycle,
crank angle 0..720 deg with 0 = firing TDC (the house convention of
examples/reference_run.py), pressures in Pa, relative ring positions in the
groove (0 = lower flank, 1 = upper flank) and mass flows in kg/s, positive
downward. The figures show bar, g/s and mg.

The paper's locations: (1) = second land (land2.p), (2) = third land
(land3.p), (3) = crankcase. Where the paper gives a number (peak pressures,
Section 3.1-3.3; blow-by, Section 3.5) it is drawn beside ours.

Run this file directly for a self-test on synthetic traces (no FMU needed):
    .venv/bin/python examples/paper/figures.py [OUT_DIR]
"""
import dataclasses
import pathlib
import sys
import textwrap

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent.parent
if str(ROOT / "examples") not in sys.path:
    sys.path.insert(0, str(ROOT / "examples"))

import reference_run  # noqa: E402  (decorate_crank_axis, crank_axis_label, units)

BAR = reference_run.BAR                          # Pa
MILLIGRAM = reference_run.MILLIGRAM              # kg
GRAM_PER_SECOND = reference_run.GRAM_PER_SECOND  # kg/s
RINGS = (1, 2, 3)
DPI = 120

CASE_KEYS = ("reference", "mod1", "mod2", "mod3", "mod4", "mod5", "mod6")
FIGURE_NAMES = (
    "fig10_pressures_reference.png",
    "fig11_ring_positions_reference.png",
    "fig12_flows_reference.png",
    "fig13_pressures_gap_mods.png",
    "fig14_ring_positions_gap_mods.png",
    "fig15_flows_gap_mods.png",
    "fig16_pressures_mass_mod.png",
    "fig17_ring_positions_mass_mod.png",
    "fig18_edge_positions_twist_mods.png",
    "fig19_blowby_per_modification.png",
    "comparison.png",
)
TRACE_KEYS = (
    ["angle_deg", "p_cyl", "land2.p", "land3.p", "p_crankcase", "blowby.mdot"]
    + [f"ring{ring}.{name}" for ring in RINGS
       for name in ("lift", "lift_ID", "lift_OD", "mdot_gap", "mdot_flank", "mdot_upper_flank")]
)

# Peak pressures at locations (1) and (2) as the paper states them (Sections 3.1-3.3):
# the reference in bar, the modifications as changes of the reference peak. Modification 3
# is only said to stay below 2 bar, modifications 5 and 6 have no pressure figure.
PAPER_REFERENCE_PEAK = (3.89 * BAR, 1.59 * BAR)
PAPER_PEAK_CHANGE = {       # relative change of the peak at locations (1), (2)
    "mod1": (-0.1112, +0.105),
    "mod2": (+0.705, +0.382),   # location (1): 6.63 bar
    "mod4": (-0.07, -0.0738),
}
PAPER_PEAK_NOTE = {"mod3": "paper: below 2 bar at (1) and (2)"}

LOCATION_STYLE = {          # trace key -> (label, colour)
    "land2.p": ("location (1): second land", "tab:red"),
    "land3.p": ("location (2): third land", "tab:blue"),
    "p_crankcase": ("location (3): crankcase", "tab:green"),
}
RING_NAMES = {1: "ring 1 (top compression ring)", 2: "ring 2 (second compression ring)",
              3: "ring 3 (oil control ring)"}
RING_COLORS = {1: "tab:red", 2: "tab:blue", 3: "tab:purple"}
REFERENCE_STYLE = dict(color="0.55", linestyle="--", linewidth=1.1)
OURS_COLOR = "tab:blue"
PAPER_COLOR = "tab:red"


@dataclasses.dataclass
class Case:
    """What write_figures reads from one case (any object with these attributes will do)."""
    label: str                  # e.g. "Modification 1: gap1 -25 %, gap2 +25 %"
    trace: dict                 # name -> 1-D array over the last cycle (see TRACE_KEYS)
    blowby_per_cycle: float     # kg, settled value
    blowby_history: list        # kg per cycle, every simulated cycle
    paper_blowby: float = None  # kg per cycle, when the paper gives a number


def paper_peak_pressures(key):
    """(location 1, location 2) peak pressure in Pa according to the paper, or None each."""
    if key == "reference":
        return PAPER_REFERENCE_PEAK
    if key in PAPER_PEAK_CHANGE:
        return tuple(peak * (1.0 + change)
                     for peak, change in zip(PAPER_REFERENCE_PEAK, PAPER_PEAK_CHANGE[key]))
    return (None, None)


# ---------------------------------------------------------------------------
# Entry point


def write_figures(cases, out_dir):
    """Write the figures of FIGURE_NAMES into out_dir (created if needed) and return
    their paths, in that order. Raises ValueError if a case or trace entry is missing."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as pyplot

    check_cases(cases)
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    writers = (fig10_pressures_reference, fig11_ring_positions_reference, fig12_flows_reference,
               fig13_pressures_gap_mods, fig14_ring_positions_gap_mods, fig15_flows_gap_mods,
               fig16_pressures_mass_mod, fig17_ring_positions_mass_mod,
               fig18_edge_positions_twist_mods, fig19_blowby_per_modification, comparison)
    paths = []
    with matplotlib.rc_context({"svg.hashsalt": "ringpack", "font.size": 10}):
        for name, writer in zip(FIGURE_NAMES, writers):
            figure = writer(cases, pyplot)
            path = out_dir / name
            figure.savefig(path, dpi=DPI)
            pyplot.close(figure)
            paths.append(path)
    return paths


def check_cases(cases):
    missing = [key for key in CASE_KEYS if key not in cases]
    if missing:
        raise ValueError(f"figures: cases missing: {', '.join(missing)} (need {', '.join(CASE_KEYS)})")
    for key in CASE_KEYS:
        trace = cases[key].trace
        absent = [name for name in TRACE_KEYS if name not in trace]
        if absent:
            raise ValueError(f"figures: trace of case {key!r} has no {', '.join(absent)}")
        sizes = {np.asarray(trace[name]).size for name in TRACE_KEYS}
        if len(sizes) != 1:
            raise ValueError(f"figures: trace arrays of case {key!r} differ in length: {sorted(sizes)}")


# ---------------------------------------------------------------------------
# Shared drawing helpers


def trace_of(case, name):
    return np.asarray(case.trace[name], dtype=float)


def short_label(key, case, width=16):
    """Tick label for bar charts: "mod 1" plus the part of the label after the colon."""
    head = "reference" if key == "reference" else f"mod {key[3:]}"
    detail = case.label.split(":", 1)[1].strip() if ":" in case.label else ""
    lines = [head]
    for part in detail.split(","):   # one line per changed parameter, wrapped if long
        part = part.strip().replace(" %", "\u00a0%")   # keep "-25 %" together
        lines += textwrap.wrap(part, width, break_on_hyphens=False)
    return "\n".join(lines)


def crank_axes(axes, bottom_label=True):
    """House crank-angle axes (0..720 deg, stroke boundaries; stroke names on the top one)."""
    axes = list(np.ravel(axes))
    for index, axis in enumerate(axes):
        reference_run.decorate_crank_axis(axis, stroke_labels=(index == 0))
    if bottom_label:
        reference_run.crank_axis_label(axes[-1])


def panel_title(axis, text, top=False):
    """Left-aligned panel title; the top panel leaves room for the stroke names."""
    axis.set_title(text, loc="left", fontsize=10, pad=17 if top else 4)


def draw_pressures(axis, case, key, reference=None):
    """Pressures at locations (1)-(3) of `case` in bar, the reference's (1) and (2) dashed
    grey when given, and the paper's peaks at (1) and (2) dotted where it states them."""
    angle = trace_of(case, "angle_deg")
    for name, (label, color) in LOCATION_STYLE.items():
        axis.plot(angle, trace_of(case, name) / BAR, color=color,
                  linewidth=1.2 if name == "p_crankcase" else 1.7, label=label)
    if reference is not None:
        for index, name in enumerate(("land2.p", "land3.p")):
            axis.plot(angle, trace_of(reference, name) / BAR, **REFERENCE_STYLE,
                      label="reference, locations (1) and (2)" if index == 0 else None)
    tops = [trace_of(case, "land2.p").max() / BAR]
    for peak, name in zip(paper_peak_pressures(key), ("land2.p", "land3.p")):
        if peak is not None:
            label, color = LOCATION_STYLE[name]
            axis.axhline(peak / BAR, color=color, linestyle=":", linewidth=1.2,
                         label=f"paper's peak, {label.split(':')[0]}: {peak / BAR:.2f} bar")
            tops.append(peak / BAR)
    if reference is not None:
        tops.append(trace_of(reference, "land2.p").max() / BAR)
    axis.set_ylim(0.0, 1.3 * max(tops))
    axis.set_ylabel("pressure [bar]")


def peak_change_text(case, key, reference):
    """"peak (1) +x % (paper +y %), peak (2) ..." of `case` against the reference."""
    parts = []
    paper = PAPER_PEAK_CHANGE.get(key, (None, None))
    for index, name in enumerate(("land2.p", "land3.p")):
        ours = trace_of(case, name).max() / trace_of(reference, name).max() - 1.0
        text = f"peak ({index + 1}) {100.0 * ours:+.1f} %"
        if paper[index] is not None:
            text += f" (paper {100.0 * paper[index]:+.1f} %)"
        parts.append(text)
    note = f"; {PAPER_PEAK_NOTE[key]}" if key in PAPER_PEAK_NOTE else ""
    return "vs reference: " + ", ".join(parts) + note


def draw_lift(axis, case, ring, reference=None):
    """Relative position of `ring` in its groove, the reference's dashed grey when given."""
    angle = trace_of(case, "angle_deg")
    if reference is not None:
        axis.plot(angle, trace_of(reference, f"ring{ring}.lift"), **REFERENCE_STYLE, label="reference")
    axis.plot(angle, trace_of(case, f"ring{ring}.lift"), color=RING_COLORS[ring], linewidth=1.6,
              label=RING_NAMES[ring])
    position_axis(axis)


def position_axis(axis, ylabel="position [-]"):
    axis.set_ylim(-0.08, 1.08)
    axis.set_yticks([0.0, 0.5, 1.0])
    axis.set_ylabel(ylabel)


def symlog_threshold(small, large):
    """None if a linear flow axis shows all curves well, else the threshold of a
    symmetric-log axis: the `large` curves peak more than five times higher than the
    `small` ones, so the axis is linear up to the small curves' peak (rounded up), where
    they keep their shape, and logarithmic beyond."""
    small_peak = max(float(np.abs(curve).max()) for curve in small)
    large_peak = max(float(np.abs(curve).max()) for curve in large)
    if small_peak <= 0.0 or large_peak <= 5.0 * small_peak:
        return None
    threshold = float(f"{small_peak:.1g}")   # round, so that the tick labels stay short
    return threshold if threshold >= small_peak else 2.0 * threshold


def flow_scale(axis, threshold):
    """Apply symlog_threshold's result to `axis`; returns a note for the panel, or ''."""
    from matplotlib.ticker import FuncFormatter

    if threshold is None:
        return ""
    axis.set_yscale("symlog", linthresh=threshold, linscale=2.0)
    axis.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    return f"linear within ±{threshold:g} g/s, logarithmic beyond"


def draw_flow_legend(axis, note):
    axis.axhline(0.0, color="0.3", linewidth=0.7)
    axis.set_ylabel("mass flow [g/s]")
    axis.legend(loc="upper right", fontsize=8, framealpha=0.9)
    if note:
        axis.text(0.995, 0.03, note, transform=axis.transAxes, ha="right", va="bottom",
                  fontsize=7.5, color="0.3")


def bar_pairs(axis, cases, ours, paper, unit, decimals):
    """Grouped bars per case: ours, and the paper's beside it where known; each bar
    annotated with its value and its change against its own reference."""
    keys = list(CASE_KEYS)
    x = np.arange(len(keys))
    width = 0.38
    ours = np.array([ours[key] for key in keys], dtype=float)
    axis.bar(x - width / 2, ours, width, color=OURS_COLOR, label="RingPack")
    known = [index for index, key in enumerate(keys) if paper.get(key) is not None]
    paper_values = np.array([paper[keys[index]] for index in known], dtype=float)
    if known:
        axis.bar(x[known] + width / 2, paper_values, width, color=PAPER_COLOR, alpha=0.75,
                 hatch="//", edgecolor="white", label="paper")

    def annotate(index, position, value, base):
        text = f"{value:.{decimals}f}"
        if index > 0 and base is not None and base > 0.0:   # index 0 is the reference
            text += f" ({100.0 * (value / base - 1.0):+.1f} %)"
        axis.annotate(text, (position, value), xytext=(0, 3), textcoords="offset points",
                      ha="center", va="bottom", rotation=90, fontsize=8)

    for index, value in enumerate(ours):
        annotate(index, x[index] - width / 2, value, ours[0])
    paper_base = paper.get("reference")
    for index, value in zip(known, paper_values):
        annotate(index, x[index] + width / 2, value, paper_base)
    axis.set_xticks(x, [short_label(key, cases[key], width=12) for key in keys], fontsize=8)
    top = max(ours.max(), paper_values.max() if known else 0.0)
    axis.set_ylim(0.0, 1.6 * top if top > 0.0 else 1.0)   # room for the rotated labels
    axis.set_ylabel(unit)
    axis.grid(True, axis="y", alpha=0.35)
    axis.legend(loc="upper left", fontsize=8.5, framealpha=0.9)


# ---------------------------------------------------------------------------
# Section 3.1: reference conditions


def fig10_pressures_reference(cases, pyplot):
    """Counterpart of Fig. 10: pressures at locations (1)-(3), reference; cylinder
    pressure on the right axis."""
    case = cases["reference"]
    figure, axis = pyplot.subplots(figsize=(10, 5.6), layout="constrained")
    cylinder = axis.twinx()
    angle = trace_of(case, "angle_deg")
    p_cyl = trace_of(case, "p_cyl") / BAR
    cylinder.plot(angle, p_cyl, color="0.45", linestyle="--", linewidth=1.2,
                  label="cylinder (right axis)")
    cylinder.set_ylim(0.0, 1.1 * p_cyl.max())
    cylinder.set_ylabel("cylinder pressure [bar]", color="0.35")
    cylinder.tick_params(axis="y", colors="0.35")
    draw_pressures(axis, case, "reference")
    axis.set_zorder(cylinder.get_zorder() + 1)   # land curves above the cylinder curve
    axis.patch.set_visible(False)
    handles, labels = axis.get_legend_handles_labels()
    extra_handles, extra_labels = cylinder.get_legend_handles_labels()
    axis.legend(handles + extra_handles, labels + extra_labels, loc="upper right", fontsize=8.5,
                framealpha=0.9)
    crank_axes(axis)
    peaks = ", ".join(f"({index + 1}) {trace_of(case, name).max() / BAR:.2f} bar"
                      for index, name in enumerate(("land2.p", "land3.p")))
    panel_title(axis, f"{case.label}: peak {peaks}", top=True)
    figure.suptitle("Pressure at the ring-pack locations, reference conditions (cf. paper Fig. 10)")
    return figure


def fig11_ring_positions_reference(cases, pyplot):
    """Counterpart of Fig. 11: relative position of rings 1-3 in their grooves, reference."""
    case = cases["reference"]
    figure, axes = pyplot.subplots(3, 1, figsize=(10, 7), sharex=True, layout="constrained")
    for axis, ring in zip(axes, RINGS):
        draw_lift(axis, case, ring)
        axis.legend(loc="upper right", fontsize=8.5, framealpha=0.9)
        right = axis.secondary_yaxis("right")
        right.set_yticks([0.0, 1.0], labels=["groove bottom", "groove top"], fontsize=8)
    crank_axes(axes)
    panel_title(axes[0], case.label, top=True)
    figure.suptitle("Relative position of the rings in their grooves, reference conditions "
                    "(0 = lower flank, 1 = upper flank; cf. paper Fig. 11)")
    return figure


def draw_groove_flows(axis, case, ring):
    """The three flows of groove `ring`: in over the upper flank, out over the lower
    flank, and past the ring through its end gap (g/s, positive downward)."""
    angle = trace_of(case, "angle_deg")
    above = {1: "cylinder", 2: "land 2", 3: "land 3"}[ring]
    below = {1: "land 2", 2: "land 3", 3: "crankcase"}[ring]
    curves = {
        "mdot_upper_flank": (f"upper flank: {above} into groove {ring}", RING_COLORS[ring], "-"),
        "mdot_flank": (f"lower flank: groove {ring} to {below}", "tab:orange", "-"),
        "mdot_gap": (f"end gap: {above} to {below}", "black", "--"),
    }
    flows = {}
    for name, (label, color, style) in curves.items():
        flows[name] = trace_of(case, f"ring{ring}.{name}") / GRAM_PER_SECOND
        axis.plot(angle, flows[name], color=color, linestyle=style, linewidth=1.4, label=label)
    return flows


def fig12_flows_reference(cases, pyplot):
    """Counterpart of Fig. 12: gas flow through each groove, reference; one panel per
    ring with the flows over its upper and lower flanks and through its end gap."""
    case = cases["reference"]
    figure, axes = pyplot.subplots(3, 1, figsize=(10, 9.5), sharex=True, layout="constrained")
    for axis, ring in zip(axes, RINGS):
        flows = draw_groove_flows(axis, case, ring)
        note = flow_scale(axis, symlog_threshold([flows["mdot_flank"], flows["mdot_gap"]],
                                                 [flows["mdot_upper_flank"]]))
        panel_title(axis, f"groove {ring}, {RING_NAMES[ring]}", top=(ring == 1))
        draw_flow_legend(axis, note)
    crank_axes(axes)
    figure.suptitle("Gas flows through the grooves, reference conditions, positive = downward "
                    "(cf. paper Fig. 12)")
    return figure


# ---------------------------------------------------------------------------
# Section 3.2: ring gaps (modifications 1-3)

GAP_MODS = ("mod1", "mod2", "mod3")


def fig13_pressures_gap_mods(cases, pyplot):
    """Counterpart of Fig. 13 (a)-(c): pressures at locations (1)-(3) for modifications
    1-3, the reference's dashed grey."""
    reference = cases["reference"]
    figure, axes = pyplot.subplots(3, 1, figsize=(10, 11), sharex=True, layout="constrained")
    for index, (axis, key) in enumerate(zip(axes, GAP_MODS)):
        draw_pressures(axis, cases[key], key, reference)
        panel_title(axis, f"({'abc'[index]}) {cases[key].label}", top=(index == 0))
        axis.text(0.01, 0.96, peak_change_text(cases[key], key, reference), transform=axis.transAxes,
                  ha="left", va="top", fontsize=8, color="0.2")
        axis.legend(loc="upper right", fontsize=7.5, framealpha=0.9)
    crank_axes(axes)
    figure.suptitle("Pressure at the ring-pack locations, ring-gap modifications (cf. paper Fig. 13)")
    return figure


def ring_position_grid(cases, keys, pyplot, title):
    """Rows = rings 1-3, columns = cases `keys`, the reference dashed grey in each panel."""
    reference = cases["reference"]
    columns = len(keys)
    figure, axes = pyplot.subplots(3, columns, figsize=(max(10.0, 5.2 * columns + 1.0), 7.5), sharex=True,
                                   sharey=True, layout="constrained", squeeze=False)
    for column, key in enumerate(keys):
        for row, ring in enumerate(RINGS):
            axis = axes[row, column]
            draw_lift(axis, cases[key], ring, reference)
            reference_run.decorate_crank_axis(axis, stroke_labels=(row == 0))
            axis.set_xticks(np.arange(0, 721, 180))
            axis.set_ylabel(f"ring {ring} position [-]" if column == 0 else "")
            if row == 0:
                prefix = f"({'abc'[column]}) " if columns > 1 else ""
                axis.set_title(textwrap.fill(prefix + cases[key].label, 48), fontsize=9.5, pad=15)
        axes[-1, column].set_xlabel("crank angle [deg] (0 = firing TDC)")
    handles = [axes[row, 0].get_legend_handles_labels() for row in range(3)]
    labels = [handles[0][1][0]] + [pair[1][1] for pair in handles]       # reference, rings 1-3
    lines = [handles[0][0][0]] + [pair[0][1] for pair in handles]
    figure.legend(lines, labels, loc="outside lower center", ncol=4, fontsize=8.5)
    figure.suptitle(title)
    return figure


def fig14_ring_positions_gap_mods(cases, pyplot):
    """Counterpart of Fig. 14 (a)-(c): relative positions of rings 1-3 for modifications 1-3
    (one column each), the reference's dashed grey."""
    return ring_position_grid(cases, GAP_MODS, pyplot,
                              "Relative ring positions, ring-gap modifications "
                              "(0 = lower flank, 1 = upper flank; cf. paper Fig. 14)")


def fig15_flows_gap_mods(cases, pyplot):
    """Counterpart of Fig. 15 (a)-(c): flows into grooves 1-3 (over each ring's upper
    flank) for modifications 1-3, the reference's groove-1 inflow dashed grey."""
    reference = cases["reference"]
    figure, axes = pyplot.subplots(3, 1, figsize=(10, 11), sharex=True, layout="constrained")
    reference_inflow = trace_of(reference, "ring1.mdot_upper_flank") / GRAM_PER_SECOND

    def inflow(key, ring):
        return trace_of(cases[key], f"ring{ring}.mdot_upper_flank") / GRAM_PER_SECOND

    # One axis scale for the three panels, so that they compare directly.
    threshold = symlog_threshold([inflow(key, ring) for key in GAP_MODS for ring in (2, 3)],
                                 [inflow(key, 1) for key in GAP_MODS] + [reference_inflow])
    for index, (axis, key) in enumerate(zip(axes, GAP_MODS)):
        case = cases[key]
        angle = trace_of(case, "angle_deg")
        inflows = {}
        for ring in RINGS:
            inflows[ring] = inflow(key, ring)
            axis.plot(angle, inflows[ring], color=RING_COLORS[ring], linewidth=1.4,
                      label=f"into groove {ring} (over ring {ring}'s upper flank)")
        axis.plot(trace_of(reference, "angle_deg"), reference_inflow, **REFERENCE_STYLE,
                  zorder=3, label="reference, into groove 1")
        note = flow_scale(axis, threshold)
        peak = inflows[1].max() / reference_inflow.max() - 1.0 if reference_inflow.max() > 0 else 0.0
        panel_title(axis, f"({'abc'[index]}) {case.label}; peak inflow into groove 1 "
                          f"{100.0 * peak:+.1f} % vs reference", top=(index == 0))
        draw_flow_legend(axis, note)
    crank_axes(axes)
    figure.suptitle("Gas flow into the grooves, ring-gap modifications, positive = downward "
                    "(cf. paper Fig. 15)")
    return figure


# ---------------------------------------------------------------------------
# Section 3.3: ring mass (modification 4)


def fig16_pressures_mass_mod(cases, pyplot):
    """Counterpart of Fig. 16: pressures at locations (1)-(3) for modification 4, the
    reference's dashed grey."""
    reference, case = cases["reference"], cases["mod4"]
    figure, axis = pyplot.subplots(figsize=(10, 5.6), layout="constrained")
    draw_pressures(axis, case, "mod4", reference)
    axis.text(0.01, 0.96, peak_change_text(case, "mod4", reference), transform=axis.transAxes,
              ha="left", va="top", fontsize=8.5, color="0.2")
    axis.legend(loc="upper right", fontsize=8, framealpha=0.9)
    crank_axes(axis)
    panel_title(axis, case.label, top=True)
    figure.suptitle("Pressure at the ring-pack locations, ring-mass modification (cf. paper Fig. 16)")
    return figure


def fig17_ring_positions_mass_mod(cases, pyplot):
    """Counterpart of Fig. 17: relative positions of rings 1-3 for modification 4, the
    reference's dashed grey."""
    return ring_position_grid(cases, ("mod4",), pyplot,
                              "Relative ring positions, ring-mass modification "
                              "(0 = lower flank, 1 = upper flank; cf. paper Fig. 17)")


# ---------------------------------------------------------------------------
# Section 3.4: twist (modifications 5 and 6)


def fig18_edge_positions_twist_mods(cases, pyplot):
    """Counterpart of Fig. 18 (a), (b): relative positions of the inner (ID) and outer (OD)
    edges of rings 1 and 2 for modification 5 (positive twist) and 6 (negative twist);
    the reference's mean ring position thin grey."""
    reference = cases["reference"]
    figure, axes = pyplot.subplots(2, 2, figsize=(12.5, 6.8), sharex=True, sharey=True,
                                   layout="constrained")
    for column, key in enumerate(("mod5", "mod6")):
        case = cases[key]
        angle = trace_of(case, "angle_deg")
        for row, ring in enumerate((1, 2)):
            axis = axes[row, column]
            axis.plot(trace_of(reference, "angle_deg"), trace_of(reference, f"ring{ring}.lift"),
                      color="0.6", linewidth=0.9, label="reference (ring position)")
            axis.plot(angle, trace_of(case, f"ring{ring}.lift_ID"), color=RING_COLORS[ring],
                      linewidth=1.6, label=f"ring {ring}, inner edge (ID)")
            axis.plot(angle, trace_of(case, f"ring{ring}.lift_OD"), color="tab:orange",
                      linewidth=1.3, linestyle="--", label=f"ring {ring}, outer edge (OD)")
            position_axis(axis, f"ring {ring} position [-]" if column == 0 else "")
            axis.set_ylim(-0.08, 1.4)   # room for the legend above the curves
            reference_run.decorate_crank_axis(axis, stroke_labels=(row == 0))
            axis.set_xticks(np.arange(0, 721, 180))
            axis.legend(loc="upper right", fontsize=7.5, framealpha=0.9)
            if row == 0:
                axis.set_title(f"({'ab'[column]}) {case.label}", fontsize=9.5, pad=15)
        axes[-1, column].set_xlabel("crank angle [deg] (0 = firing TDC)")
    figure.suptitle("Relative positions of the ring edges, twist modifications "
                    "(0 = lower flank, 1 = upper flank; cf. paper Fig. 18)")
    return figure


# ---------------------------------------------------------------------------
# Section 3.5: blow-by


def fig19_blowby_per_modification(cases, pyplot):
    """Counterpart of Fig. 19: settled blow-by per case in mg/cycle, ours beside the
    paper's where it gives a number, with the change against the reference; on the
    right, the blow-by of every simulated cycle (how it settled)."""
    from matplotlib.ticker import MaxNLocator

    figure, (axis, history) = pyplot.subplots(1, 2, figsize=(13, 5.6), layout="constrained",
                                              gridspec_kw={"width_ratios": [3.0, 1.3]})
    ours = {key: cases[key].blowby_per_cycle / MILLIGRAM for key in CASE_KEYS}
    paper = {key: (None if cases[key].paper_blowby is None else cases[key].paper_blowby / MILLIGRAM)
             for key in CASE_KEYS}
    bar_pairs(axis, cases, ours, paper, "blow-by [mg/cycle]", decimals=3)
    axis.set_title("settled blow-by per cycle (labels: value, change vs reference)", fontsize=10,
                   loc="left")
    colors = pyplot.get_cmap("tab10")
    for index, key in enumerate(CASE_KEYS):
        values = np.asarray(cases[key].blowby_history, dtype=float) / MILLIGRAM
        history.plot(np.arange(1, values.size + 1), values, marker="o", markersize=2.5,
                     linewidth=1.0, color="black" if key == "reference" else colors(index),
                     label=short_label(key, cases[key]).split("\n")[0])
    history.xaxis.set_major_locator(MaxNLocator(integer=True))
    history.set_xlabel("cycle")
    history.set_ylabel("blow-by [mg/cycle]")
    history.set_title("blow-by of every simulated cycle", fontsize=10, loc="left")
    history.grid(True, alpha=0.35)
    history.legend(fontsize=7.5, ncol=2, framealpha=0.9)
    figure.suptitle("Blow-by for the ring-pack modifications (cf. paper Fig. 19)")
    return figure


# ---------------------------------------------------------------------------
# Summary for the README


def comparison(cases, pyplot):
    """Summary: (a) reference pressures at locations (1) and (2), (b) reference ring
    positions, (c) peak location-(1) pressure per case, (d) blow-by per case; ours beside
    the paper's where it gives numbers."""
    reference = cases["reference"]
    figure, axes = pyplot.subplots(2, 2, figsize=(13, 9), layout="constrained")
    pressures, positions, peaks, blowby = axes.ravel()
    angle = trace_of(reference, "angle_deg")

    for peak, name in zip(PAPER_REFERENCE_PEAK, ("land2.p", "land3.p")):
        label, color = LOCATION_STYLE[name]
        pressures.plot(angle, trace_of(reference, name) / BAR, color=color, linewidth=1.7, label=label)
        pressures.axhline(peak / BAR, color=color, linestyle=":", linewidth=1.2,
                          label=f"paper's peak, {label.split(':')[0]}: {peak / BAR:.2f} bar")
    top = max(trace_of(reference, "land2.p").max(), PAPER_REFERENCE_PEAK[0]) / BAR
    pressures.set_ylim(0.0, 1.3 * top)
    pressures.set_ylabel("pressure [bar]")
    pressures.legend(loc="upper right", fontsize=7.5, framealpha=0.9)
    reference_run.decorate_crank_axis(pressures)
    pressures.set_xlabel("crank angle [deg] (0 = firing TDC)")
    pressures.set_title("(a) reference: land pressures (cf. Fig. 10)", loc="left", fontsize=10, pad=15)

    # Rings stacked: ring 1 on top, each in its own 0..1 band.
    offsets = {1: 2.8, 2: 1.4, 3: 0.0}
    for ring in RINGS:
        positions.plot(angle, offsets[ring] + trace_of(reference, f"ring{ring}.lift"),
                       color=RING_COLORS[ring], linewidth=1.5)
        positions.text(712.0, offsets[ring] + 0.5, f"ring {ring}", ha="right", va="center",
                       fontsize=8.5, color=RING_COLORS[ring],
                       bbox=dict(facecolor="white", edgecolor="none", alpha=0.8))
    ticks = [offsets[ring] + value for ring in RINGS for value in (0.0, 1.0)]
    positions.set_yticks(ticks, ["0", "1"] * 3)
    for ring in (2, 3):
        positions.axhline(offsets[ring] + 1.2, color="0.3", linewidth=0.8)
    positions.set_ylim(-0.1, 3.9)
    positions.set_ylabel("position in the groove [-]  (0 = lower flank, 1 = upper)")
    reference_run.decorate_crank_axis(positions)
    positions.set_xlabel("crank angle [deg] (0 = firing TDC)")
    positions.set_title("(b) reference: ring positions (cf. Fig. 11)", loc="left", fontsize=10, pad=15)

    ours = {key: trace_of(cases[key], "land2.p").max() / BAR for key in CASE_KEYS}
    paper = {key: (None if paper_peak_pressures(key)[0] is None else paper_peak_pressures(key)[0] / BAR)
             for key in CASE_KEYS}
    bar_pairs(peaks, cases, ours, paper, "peak pressure, location (1) [bar]", decimals=2)
    peaks.set_title("(c) peak second-land pressure per case (cf. Figs. 13, 16)", loc="left", fontsize=10)

    ours = {key: cases[key].blowby_per_cycle / MILLIGRAM for key in CASE_KEYS}
    paper = {key: (None if cases[key].paper_blowby is None else cases[key].paper_blowby / MILLIGRAM)
             for key in CASE_KEYS}
    bar_pairs(blowby, cases, ours, paper, "blow-by [mg/cycle]", decimals=3)
    blowby.set_title("(d) blow-by per case (cf. Fig. 19)", loc="left", fontsize=10)
    figure.suptitle("RingPack against Hernandez-Comas et al. 2021 (SK-MDF300, 3600 rpm)")
    return figure


# ---------------------------------------------------------------------------
# Self-test on synthetic traces


def synthetic_trace(scale=1.0, shift=0.0):
    """A trace of the right shapes (pressure pulses after firing TDC, rings switching
    flanks, flow bursts), for exercising the figures without the FMU. `scale` scales the
    land pressures and flows, `shift` moves the ring switches (deg)."""
    angle = np.arange(721) * 1.0

    def pulse(centre, width):   # periodic Gaussian bump, peak 1
        distance = np.mod(angle - centre + 360.0, 720.0) - 360.0
        return np.exp(-0.5 * (distance / width) ** 2)

    def seated(start, end):     # 1 between start and end, smooth edges
        return 0.5 * (np.tanh((angle - start - shift) / 8.0) - np.tanh((angle - end - shift) / 8.0))

    trace = {
        "angle_deg": angle,
        "p_cyl": BAR * (1.0 + 72.0 * pulse(8.0, 35.0)),
        "land2.p": BAR * (1.4 + scale * 2.6 * pulse(40.0, 70.0)),
        "land3.p": BAR * (1.35 + scale * 1.8 * pulse(90.0, 90.0)),
        "p_crankcase": np.full(angle.size, 1.013 * BAR),
    }
    lifts = {1: seated(130.0, 200.0) + seated(330.0, 400.0), 2: 0.9 * seated(600.0, 660.0),
             3: seated(60.0, 170.0) + seated(420.0, 520.0)}
    for ring in RINGS:
        lift = np.clip(0.02 + 0.96 * lifts[ring], 0.0, 1.0)
        tilt = 0.04 * ring * np.sin(np.radians(angle))
        trace[f"ring{ring}.lift"] = lift
        trace[f"ring{ring}.lift_ID"] = np.clip(lift + tilt, 0.0, 1.0)
        trace[f"ring{ring}.lift_OD"] = np.clip(lift - tilt, 0.0, 1.0)
        size = scale * 1e-3 / ring
        trace[f"ring{ring}.mdot_upper_flank"] = size * (12.0 / ring * pulse(-5.0, 12.0)
                                                       - 6.0 / ring * pulse(50.0, 15.0))
        trace[f"ring{ring}.mdot_flank"] = size * (pulse(20.0, 25.0) - 0.3 * pulse(170.0, 10.0))
        trace[f"ring{ring}.mdot_gap"] = size * 0.6 * (pulse(15.0, 40.0) + 0.05)
    trace["blowby.mdot"] = trace["ring3.mdot_flank"] + trace["ring3.mdot_gap"]
    return trace


def synthetic_cases():
    """Seven synthetic cases with the keys and attributes write_figures expects."""
    settings = {   # key: (label, pressure/flow scale, ring shift in deg, paper blow-by in kg)
        "reference": ("Reference ring pack", 1.0, 0.0, 1.0e-6),
        "mod1": ("Modification 1: gap1 -25 %, gap2 +25 %", 0.9, 10.0, None),
        "mod2": ("Modification 2: gap1 +25 %", 1.5, -15.0, None),
        "mod3": ("Modification 3: gap1 -25 %, gap2 -25 %", 0.6, 20.0, 0.63e-6),
        "mod4": ("Modification 4: mass1 +50 %, mass2 +50 %", 0.93, 5.0, None),
        "mod5": ("Modification 5: positive twist", 0.95, -5.0, 1.0e-6 - 7.33e-8),
        "mod6": ("Modification 6: negative twist", 1.1, 15.0, 1.0e-6 + 1.61e-7),
    }
    cases = {}
    for key, (label, scale, shift, paper) in settings.items():
        history = [1.3e-6 * scale * (1.0 + 0.5 * np.exp(-cycle)) for cycle in range(8)]
        cases[key] = Case(label=label, trace=synthetic_trace(scale, shift),
                          blowby_per_cycle=history[-1], blowby_history=history, paper_blowby=paper)
    return cases


if __name__ == "__main__":
    import tempfile

    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(
        tempfile.mkdtemp(prefix="ringpack_figures_"))
    written = write_figures(synthetic_cases(), out)
    assert [path.name for path in written] == list(FIGURE_NAMES), written
    for path in written:
        assert path.is_file() and path.stat().st_size > 10_000, path
        print(path)
    try:
        write_figures({"reference": synthetic_cases()["reference"]}, out)
    except ValueError as error:
        print(f"missing cases rejected: {error}")
    else:
        raise AssertionError("write_figures accepted an incomplete case set")
    print(f"self-test passed: {len(written)} figures in {out}")
