"""Physics of the reference case through fmpy: SK-MDF300 at 3600 rpm, p_cyl from
examples/reference_engine.py, 1-degree communication steps, 10 cycles (fixture
`reference_run` in conftest.py), plus step-strategy and parameter checks.

The model has genuine cycle-to-cycle variability of a few per cent (coexisting periodic
orbits), so results from different step strategies are compared as multi-cycle means."""
import math

import numpy as np
import pytest

import helpers_fmu as h
from helpers_fmu import BAR, FOUR_PI, OMEGA, VARIABLES

MG = 1.0e-6  # kg
SETTLED = slice(3, None)     # cycles 4.. (index 0 = cycle 1)
COMPARED = slice(3, 8)       # cycles 4..8 for the step-strategy comparisons
PRESSURES = ["land2.p", "land3.p", "groove1.p", "groove2.p", "groove3.p"]


def report(**numbers):
    """Print measured numbers (shown with pytest -s or on failure)."""
    print(" ".join(f"{key}={value}" for key, value in numbers.items()))


# --------------------------------------------------------------------------------------
# Reference case: ranges.

def test_reference_run_covers_ten_cycles(reference_run):
    assert reference_run.completed_cycles == 10
    assert len(reference_run.schedule) == 7200


def test_blowby_per_cycle(reference_run):
    per_cycle = reference_run.per_cycle()
    report(blowby_mg_per_cycle=np.round(per_cycle / MG, 4).tolist())
    settled = per_cycle[SETTLED]
    mean = settled.mean()
    assert 1.8 * MG <= mean <= 2.1 * MG, f"mean blow-by over cycles 4-10 = {mean / MG:.4f} mg"
    # Cycle-to-cycle variability of a few per cent, not more.
    assert np.all(np.abs(settled / mean - 1.0) < 0.15), settled / MG
    # Warm-up: the pack fills from crankcase pressure, so the first cycles blow by less.
    assert per_cycle[0] < per_cycle[1] < per_cycle[2] <= 1.05 * mean


def test_blowby_fraction_of_trapped_mass(reference_run):
    trapped = reference_run["engine.trapped_mass"][-1]
    assert trapped == pytest.approx(h.reference_engine.trapped_mass(), rel=1e-9)
    assert 0.25e-3 < trapped < 0.35e-3
    fraction = reference_run.per_cycle("blowby.fraction")
    report(blowby_fraction_percent=np.round(100 * fraction, 3).tolist())
    assert np.all((0.003 <= fraction[2:]) & (fraction[2:] <= 0.02)), fraction
    np.testing.assert_allclose(fraction, reference_run.per_cycle() / trapped, rtol=1e-9)


def test_trapped_mass_is_taken_at_inlet_valve_closing(reference_run):
    """0 before the first IVC at 575 deg, then p V / (R T) at IVC."""
    trapped = reference_run["engine.trapped_mass"]
    angle = reference_run.angle_deg
    assert np.all(trapped[angle < 575.0 - 1e-9] == 0.0)
    assert np.all(trapped[angle >= 575.0] > 0.0)
    ivc = VARIABLES["engine.ivc_angle"].start
    assert math.degrees(ivc) == pytest.approx(575.0, abs=1e-9)


def test_land_pressure_peaks(reference_run):
    p_cyl_peak = max(reference_run.schedule.p)
    assert p_cyl_peak == pytest.approx(74.0 * BAR, rel=0.01)
    land2 = reference_run.cycle_peaks("land2.p")
    land3 = reference_run.cycle_peaks("land3.p")
    report(land2_peak_bar=np.round(land2 / BAR, 3).tolist(), land3_peak_bar=np.round(land3 / BAR, 3).tolist(),
           p_cyl_peak_bar=round(p_cyl_peak / BAR, 3))
    ratio = land2[2:] / p_cyl_peak
    assert np.all((0.05 <= ratio) & (ratio <= 0.40)), ratio
    assert np.all(land3 < land2), (land3, land2)
    # The third land is filled through rings 1 and 2: its peak is still well above the
    # crankcase pressure.
    assert np.all(land3[2:] > 1.5 * VARIABLES["p_crankcase"].start)


def test_pressures_positive_and_bounded(reference_run):
    p_cyl_peak = max(reference_run.schedule.p)
    for name in PRESSURES:
        series = np.concatenate(([reference_run.at_start(name)], reference_run[name]))
        assert np.all(np.isfinite(series)), name
        assert series.min() > 0.5 * BAR, (name, series.min())
        assert series.max() <= p_cyl_peak, (name, series.max())
    # Before the first step the pack is at crankcase pressure.
    for name in PRESSURES:
        assert reference_run.at_start(name) == VARIABLES["p_crankcase"].start


def test_ring_lifts_and_axial_positions(reference_run):
    for ring in (1, 2, 3):
        lift = reference_run[f"ring{ring}.lift"]
        z = reference_run[f"ring{ring}.z"]
        clearance = VARIABLES[f"ring{ring}.groove_clearance"].start
        assert np.all((0.0 <= lift) & (lift <= 1.0)), ring
        assert np.all((0.0 <= z) & (z <= clearance)), ring
        np.testing.assert_allclose(z, lift * clearance, rtol=1e-12, atol=1e-18)
        # The rings really move through their grooves during a cycle.
        assert lift.max() - lift.min() > 0.5, (ring, lift.min(), lift.max())
        # Without static twist both edges lift with the ring.
        np.testing.assert_allclose(reference_run[f"ring{ring}.lift_ID"], lift, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(reference_run[f"ring{ring}.lift_OD"], lift, rtol=1e-12, atol=1e-15)
        assert np.all(reference_run[f"ring{ring}.twist"] == 0.0)


def test_axial_lift_is_clamped_to_the_groove_clearance_parameter(fmu):
    clearances = {"ring1.groove_clearance": 1.0e-4, "ring2.groove_clearance": 3.0e-5,
                  "ring3.groove_clearance": 6.0e-5}
    run = h.simulate(fmu, h.Schedule.fixed(1.5), parameters=clearances)
    for ring in (1, 2, 3):
        clearance = clearances[f"ring{ring}.groove_clearance"]
        z, lift = run[f"ring{ring}.z"], run[f"ring{ring}.lift"]
        assert np.all((0.0 <= z) & (z <= clearance)), ring
        np.testing.assert_allclose(z, lift * clearance, rtol=1e-12, atol=1e-18)
        assert z.max() > 0.5 * clearance, ring


def test_crevice_and_blowback_per_cycle(reference_run):
    crevice = reference_run.per_cycle("crevice.per_cycle")
    blowback = reference_run.per_cycle("blowback.per_cycle")
    report(crevice_mg=np.round(crevice / MG, 3).tolist(), blowback_mg=np.round(blowback / MG, 3).tolist())
    assert np.all((10 * MG <= crevice[SETTLED]) & (crevice[SETTLED] <= 20 * MG)), crevice / MG
    # Blow-back (the upward part of ring 1's flows) is non-negative by definition, and
    # present: gas does return from the second land every cycle.
    assert np.all(blowback >= 0.0)
    assert np.all(blowback[SETTLED] > 0.0)


def test_volumetric_blowby(reference_run):
    vdot = reference_run.per_cycle("blowby.Vdot")
    litres_per_minute = vdot * 60000.0
    report(blowby_L_per_min=np.round(litres_per_minute, 3).tolist())
    assert np.all((3.0 <= litres_per_minute[SETTLED]) & (litres_per_minute[SETTLED] <= 4.0)), litres_per_minute
    # At crankcase conditions (p_crankcase, engine.T_crankcase, gas.R) over one cycle period.
    density = VARIABLES["p_crankcase"].start / (VARIABLES["gas.R"].start * VARIABLES["engine.T_crankcase"].start)
    period = FOUR_PI / OMEGA
    np.testing.assert_allclose(vdot, reference_run.per_cycle() / period / density, rtol=1e-9)


def test_per_cycle_outputs_are_zero_until_a_cycle_completes(reference_run):
    first_cycle = reference_run.angle_deg < 720.0 - 1e-9
    assert first_cycle.sum() == 719
    for name in ["blowby.per_cycle", "blowby.Vdot", "blowby.fraction", "blowback.per_cycle", "crevice.per_cycle"]:
        assert reference_run.at_start(name) == 0.0
        assert np.all(reference_run[name][first_cycle] == 0.0), name
        assert reference_run[name][719] > 0.0, name    # after the step ending at 720 deg


def test_per_cycle_outputs_wait_for_a_full_cycle_when_starting_mid_cycle(fmu):
    """theta_start = 360 deg: the boundary at 720 deg ends only half a cycle; the first
    blow-by per cycle appears at 1440 deg."""
    schedule = h.Schedule.fixed(2.2, start_deg=360.0)
    run = h.simulate(fmu, schedule, parameters={"theta_start": math.pi * 2.0})
    assert run.at_start("theta") == pytest.approx(2.0 * math.pi, abs=1e-15)
    per_cycle = run["blowby.per_cycle"]
    nonzero = np.nonzero(per_cycle)[0]
    assert run.angle_deg[nonzero[0]] == pytest.approx(1440.0, abs=1e-9)
    assert np.all(per_cycle[nonzero[0]:] > 0.0)
    # The crank angle wraps at the 720-degree boundary.
    assert run["theta"][358] == pytest.approx(FOUR_PI - math.radians(1.0), abs=1e-9)
    assert run["theta"][360] == pytest.approx(math.radians(1.0), abs=1e-9)
    # The completed cycle 720..1440 deg blows by the same order as the reference cycle 2.
    assert 1.0 * MG < per_cycle[-1] < 2.5 * MG


# --------------------------------------------------------------------------------------
# Reference case: consistency relations.

def test_mass_conservation(reference_run):
    """cylinder.outflow_mass - blowby.mass = pack.stored_mass(t) - pack.stored_mass(0)."""
    outflow = reference_run["cylinder.outflow_mass"]
    blowby = reference_run["blowby.mass"]
    stored = reference_run["pack.stored_mass"]
    stored0 = reference_run.at_start("pack.stored_mass")
    assert reference_run.at_start("cylinder.outflow_mass") == 0.0
    assert reference_run.at_start("blowby.mass") == 0.0
    assert stored0 > 0.0
    imbalance = (outflow - blowby) - (stored - stored0)
    scale = stored.max()
    report(max_mass_imbalance_relative=float(np.abs(imbalance).max() / scale))
    assert np.abs(imbalance).max() <= 1e-9 * scale
    # Gas is stored in the pack: more than at crankcase pressure while it runs.
    assert stored.max() > 5.0 * stored0


def test_cumulative_blowby_is_the_sum_of_the_cycles(reference_run):
    boundaries = [720 * cycle - 1 for cycle in range(1, 11)]   # step ending at 720 c deg
    cumulative = reference_run["blowby.mass"][boundaries]
    np.testing.assert_allclose(cumulative, np.cumsum(reference_run.per_cycle()), rtol=1e-9)
    np.testing.assert_allclose(reference_run["blowby.per_cycle"][boundaries], reference_run.per_cycle(), rtol=0)


def test_blowby_mass_integrates_blowby_flow(reference_run):
    """blowby.mass grows by the time integral of blowby.mdot (trapezoid over 1-degree samples)."""
    time = np.array(reference_run.schedule.t[1:])
    flow = reference_run["blowby.mdot"]
    mass = reference_run["blowby.mass"]
    for cycle in (4, 7, 10):
        start, stop = 720 * (cycle - 1) - 1, 720 * cycle - 1
        integral = np.trapezoid(flow[start:stop + 1], time[start:stop + 1])
        assert integral == pytest.approx(mass[stop] - mass[start], rel=0.02), cycle


def test_flow_output_relations(reference_run):
    """blowby.mdot is ring 3's gap plus lower-flank flow; blow-back is the upward part of
    ring 1's gap and lower-flank flows; the crevice return is the upward part of ring 1's
    upper-flank flow."""
    run = reference_run
    scale = max(np.abs(run[f"ring{i}.{kind}"]).max() for i in (1, 2, 3)
                for kind in ("mdot_gap", "mdot_flank", "mdot_upper_flank"))
    np.testing.assert_allclose(run["blowby.mdot"], run["ring3.mdot_gap"] + run["ring3.mdot_flank"],
                               rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(run["blowback.mdot"],
                               np.maximum(-run["ring1.mdot_gap"], 0) + np.maximum(-run["ring1.mdot_flank"], 0),
                               rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(run["crevice.mdot_return"], np.maximum(-run["ring1.mdot_upper_flank"], 0),
                               rtol=0, atol=1e-12 * scale)
    # Flows change direction during the cycle (gas returns from the lands).
    assert run["ring1.mdot_gap"].min() < 0.0 < run["ring1.mdot_gap"].max()


def test_crank_angle_and_piston_kinematics(reference_run):
    run = reference_run
    time = np.array(run.schedule.t[1:])
    theta = run["theta"]
    assert np.all((0.0 <= theta) & (theta < FOUR_PI))
    difference = np.mod(OMEGA * time - theta + 0.5 * FOUR_PI, FOUR_PI) - 0.5 * FOUR_PI
    assert np.abs(difference).max() < 1e-9
    engine = h.reference_engine
    r, l = 0.5 * VARIABLES["engine.stroke"].start, VARIABLES["engine.rod_length"].start
    assert (r, l) == (engine.CRANK_RADIUS, engine.CONNECTING_ROD_LENGTH)
    sin, cos = np.sin(theta), np.cos(theta)
    root = np.sqrt(l**2 - (r * sin) ** 2)
    y = r * cos + root
    v = OMEGA * (-r * sin - r**2 * sin * cos / root)
    a = OMEGA**2 * (-r * cos - r**2 * (cos**2 - sin**2) / root - r**4 * sin**2 * cos**2 / root**3)
    assert np.abs(run["piston.y"] - y).max() <= 1e-12 * y.max()
    assert np.abs(run["piston.v"] - v).max() <= 1e-10 * np.abs(v).max()
    assert np.abs(run["piston.a"] - a).max() <= 1e-10 * np.abs(a).max()
    # Firing TDC at theta = 0: the pin is at its highest there.
    assert run.at_start("piston.y") == pytest.approx(r + l, rel=1e-15)


def test_friction_is_not_modelled_yet(reference_run):
    for name in ["friction.F", "friction.power", "ring1.F_friction", "ring2.F_friction", "ring3.F_friction"]:
        assert np.all(reference_run[name] == 0.0), name


def test_all_outputs_finite(reference_run):
    assert np.all(np.isfinite(reference_run.values))
    assert np.all(np.isfinite(reference_run.initial))


# --------------------------------------------------------------------------------------
# Physical sensitivities.

@pytest.fixture(scope="module")
def five_cycle_runs(fmu):
    def run(gap_factor):
        parameters = {f"ring{i}.end_gap": gap_factor * VARIABLES[f"ring{i}.end_gap"].start for i in (1, 2, 3)}
        return h.simulate(fmu, h.Schedule.fixed(5), parameters=parameters)
    return {factor: run(factor) for factor in (0.5, 1.0, 2.0)}


def test_larger_end_gaps_blow_by_more(five_cycle_runs):
    blowby = {factor: run.per_cycle()[2:].mean() for factor, run in five_cycle_runs.items()}
    land2 = {factor: run.cycle_peaks("land2.p")[2:].mean() for factor, run in five_cycle_runs.items()}
    report(blowby_mg_by_gap_factor={k: round(v / MG, 4) for k, v in blowby.items()})
    assert blowby[0.5] < 0.8 * blowby[1.0]
    assert blowby[2.0] > 1.25 * blowby[1.0]
    # A larger ring-1 gap lets more gas into the second land.
    assert land2[0.5] < land2[1.0] < land2[2.0]


def test_no_pressure_difference_no_blowby(fmu):
    """p_cyl = p_crankcase throughout: the pack stays at crankcase pressure, nothing blows by."""
    schedule = h.Schedule.fixed(2.1, derivatives=False)
    schedule.p = [VARIABLES["p_crankcase"].start] * len(schedule.p)
    run = h.simulate(fmu, schedule)
    assert np.abs(run.per_cycle()).max() < 1e-6 * 2.0 * MG
    for name in PRESSURES:
        assert np.abs(run[name] - VARIABLES["p_crankcase"].start).max() < 1.0, name
    assert np.abs(run["pack.stored_mass"] / run.at_start("pack.stored_mass") - 1.0).max() < 1e-9


def test_higher_cylinder_pressure_blows_by_more(fmu, reference_run):
    run = h.simulate(fmu, h.Schedule.fixed(4, pressure_scale=1.3))
    assert run.per_cycle()[2:4].mean() > 1.05 * reference_run.per_cycle()[2:4].mean()


# --------------------------------------------------------------------------------------
# Variable versus fixed communication steps (piecewise-linear input in both cases).

@pytest.fixture(scope="module")
def alternating_run(fmu):
    return h.simulate(fmu, h.Schedule([0.5, 1.5] * 3600))


@pytest.fixture(scope="module")
def random_run(fmu):
    rng = np.random.default_rng(20240613)
    steps = rng.uniform(0.3, 2.0, size=12000)
    count = int(np.searchsorted(np.cumsum(steps), 7200.0)) + 1
    return h.simulate(fmu, h.Schedule(steps[:count]))


@pytest.mark.parametrize("strategy", ["alternating_run", "random_run"])
def test_variable_steps_agree_with_fixed_steps(request, reference_run, strategy):
    run = request.getfixturevalue(strategy)
    assert run.completed_cycles == 10
    fixed_blowby = reference_run.per_cycle()[COMPARED].mean()
    variable_blowby = run.per_cycle()[COMPARED].mean()
    fixed_peak = reference_run.cycle_peaks("land2.p")[COMPARED].mean()
    variable_peak = run.cycle_peaks("land2.p")[COMPARED].mean()
    report(strategy=strategy, blowby_mg=(round(fixed_blowby / MG, 4), round(variable_blowby / MG, 4)),
           land2_peak_bar=(round(fixed_peak / BAR, 3), round(variable_peak / BAR, 3)))
    assert variable_blowby == pytest.approx(fixed_blowby, rel=0.10)
    assert variable_peak == pytest.approx(fixed_peak, rel=0.05)
    # Conservation holds whatever the steps.
    imbalance = (run["cylinder.outflow_mass"] - run["blowby.mass"]) - (
        run["pack.stored_mass"] - run.at_start("pack.stored_mass"))
    assert np.abs(imbalance).max() <= 1e-9 * run["pack.stored_mass"].max()


def test_input_derivatives_interpolate_inside_the_step(fmu):
    """One 10-degree step with a derivative reaches the same state as ten 1-degree steps of
    the same linear ramp set piecewise (to integration accuracy), while a zero-order hold
    over the same 10 degrees does not."""
    p0, p1 = 30.0 * BAR, 50.0 * BAR
    h10 = math.radians(10.0) / OMEGA
    rate = (p1 - p0) / h10
    vrs = [h.VR[name] for name in ["land2.p", "groove1.p", "ring1.z", "cylinder.outflow_mass"]]

    def run(substeps, with_rate):
        slave = h.initialized_slave(fmu)
        try:
            t, step = 0.0, h10 / substeps
            for k in range(substeps):
                slave.setReal([h.VR["p_cyl"]], [p0 + rate * (t if with_rate else 0.0)])
                if with_rate:
                    slave.setRealInputDerivatives([h.VR["p_cyl"]], [1], [rate])
                slave.doStep(t, step)
                t += step
            return np.array(slave.getReal(vrs)), slave.getReal([h.VR["p_cyl"]])[0]
        finally:
            h.dispose(slave)

    one_step, p_after = run(1, True)
    ten_steps, _ = run(10, True)
    held, p_held = run(1, False)
    assert p_after == pytest.approx(p1, rel=1e-12), "the input stands at the end of its ramp"
    assert p_held == p0
    np.testing.assert_allclose(one_step, ten_steps, rtol=2e-3)
    assert abs(held[0] - one_step[0]) > 10 * abs(ten_steps[0] - one_step[0])
    assert held[3] < one_step[3], "a held (lower) pressure pushes less gas into the pack"


# --------------------------------------------------------------------------------------
# The crank angle is integrated from omega.

def test_theta_integrates_omega(fmu):
    slave = h.initialized_slave(fmu)
    vr_theta, vr_omega = h.VR["theta"], h.VR["omega"]
    try:
        t = 0.0
        # Held omega: theta grows by omega h.
        slave.setReal([vr_omega], [300.0])
        slave.doStep(t, 1.0e-3)
        t += 1.0e-3
        theta1 = slave.getReal([vr_theta])[0]
        assert theta1 == pytest.approx(0.3, abs=1e-12)
        # Ramped omega: theta grows by omega h + rate h^2 / 2, and omega ends the step at
        # the end of its ramp.
        slave.setRealInputDerivatives([vr_omega], [1], [1.0e4])
        slave.doStep(t, 1.0e-3)
        t += 1.0e-3
        theta2, omega2 = slave.getReal([vr_theta, vr_omega])
        assert theta2 - theta1 == pytest.approx(0.3 + 0.5 * 1.0e4 * 1.0e-6, abs=1e-12)
        assert omega2 == pytest.approx(310.0, rel=1e-14)
        # The derivative applies to one step only.
        slave.doStep(t, 1.0e-3)
        t += 1.0e-3
        theta3 = slave.getReal([vr_theta])[0]
        assert theta3 - theta2 == pytest.approx(0.31, abs=1e-12)
        # A standing crank: theta stays, the piston stands still.
        slave.setReal([vr_omega], [0.0])
        slave.doStep(t, 1.0e-3)
        t += 1.0e-3
        theta4, velocity = slave.getReal([vr_theta, h.VR["piston.v"]])
        assert theta4 == theta3
        assert velocity == 0.0
    finally:
        h.dispose(slave)
