"""The FMU under other people's masters' step choices (issue 12): the coarse-step warning,
step-mean flows that close a cylinder model's mass and energy balances, long steps and the
temperatures as inputs, all through fmpy as a master drives it."""
import math

import numpy as np
import pytest

import helpers_fmu as h
from helpers_fmu import VR, LOG

WARNING_CATEGORY = "logStatusWarning"


def coarse_warnings(name):
    return [m for m in LOG.messages(name, WARNING_CATEGORY) if "communication step covers" in m]


@pytest.mark.parametrize("step_deg, warned", [(8.0, True), (14.4, True), (1.0, False), (6.0, False)])
def test_coarse_steps_warn_once_per_instance(fmu, step_deg, warned):
    """fmpy's simulate_fmu default here is 8 degrees and fmuCheck's 14.4: beyond the measured
    6-degree limit the FMU says so, once, naming the step and the limit, and goes on."""
    name = h.unique_name(f"coarse-{step_deg}")
    slave = h.initialized_slave(fmu, name)
    try:
        h.advance(slave, h.Schedule.fixed(1, step_deg), 0, int(720 / step_deg))
    finally:
        h.dispose(slave)
    messages = coarse_warnings(name)
    if warned:
        assert len(messages) == 1, messages
        assert f"{step_deg:.3f} degrees" in messages[0] and "6 degrees" in messages[0], messages[0]
    else:
        assert messages == []


def test_step_mean_flows_close_the_cylinder_balances_where_samples_do_not(fmu):
    """A cylinder model that sums `mdot_mean x h` gets exactly the change of
    cylinder.outflow_mass; summing the sampled instantaneous flows at 1-degree points does
    not (the flows peak between the points)."""
    schedule = h.Schedule.fixed(3)
    names = ["cylinder.mdot_out_mean", "cylinder.outflow_mass", "cylinder.H_out_mean", "cylinder.outflow_enthalpy",
             "ring1.mdot_gap", "ring1.mdot_upper_flank", "blowby.mdot_mean", "blowby.mass"]
    slave = h.initialized_slave(fmu)
    try:
        rows = h.advance(slave, schedule, 0, len(schedule), record=[VR[n] for n in names])
    finally:
        h.dispose(slave)
    column = {n: rows[:, k] for k, n in enumerate(names)}
    steps = np.array(schedule.h)
    last = slice(1440, 2160)          # the third cycle
    for mean, total in [("cylinder.mdot_out_mean", "cylinder.outflow_mass"),
                        ("cylinder.H_out_mean", "cylinder.outflow_enthalpy"),
                        ("blowby.mdot_mean", "blowby.mass")]:
        summed = float(np.sum(column[mean][last] * steps[last]))
        change = float(column[total][last.stop - 1] - column[total][last.start - 1])
        assert summed == pytest.approx(change, rel=1e-11, abs=1e-18), mean
    sampled = float(np.sum((column["ring1.mdot_gap"] + column["ring1.mdot_upper_flank"])[last] * steps[last]))
    true_loss = float(column["cylinder.outflow_mass"][last.stop - 1] - column["cylinder.outflow_mass"][last.start - 1])
    assert abs(sampled / true_loss - 1.0) > 0.05, (sampled, true_loss)
    # The enthalpy is c_p T_land per kg of the net outflow (T_land = 470 K held).
    gamma, gas_constant = 1.33, 287.0
    cp_t = gamma / (gamma - 1.0) * gas_constant * 470.0
    assert column["cylinder.H_out_mean"][last] == pytest.approx(cp_t * column["cylinder.mdot_out_mean"][last],
                                                                rel=1e-9, abs=1e-12)


def test_one_second_step_counts_every_cycle_and_logs_the_event_time(fmu):
    """One doStep of 1 s at 3600 rpm and a held 20 bar: 30 cycles, the trapped mass of a
    20-bar charge (6.23 g: a capped event list left 0), and the event log gives the last
    boundary's time, not the step's end."""
    name = h.unique_name("long-step")
    slave = h.new_slave(fmu, name, logging_on=True)
    slave.setDebugLogging(True, ["logEvents"])
    h.initialize(slave)
    try:
        slave.setReal([VR["p_cyl"]], [20e5])
        slave.doStep(0.0, 1.0 + 0.5 * h.STEP_1DEG * 360)     # half a cycle past the 30th boundary
        trapped, per_cycle = slave.getReal([VR["engine.trapped_mass"], VR["blowby.per_cycle"]])
    finally:
        h.dispose(slave)
    assert trapped == pytest.approx(6.23e-3, abs=0.01e-3)
    assert per_cycle > 0.0
    events = [m for m in LOG.messages(name, "logEvents") if m.startswith("cycle completed")]
    assert events and events[-1].startswith("cycle completed at t = 1.000000 s"), events[-1:]


def test_temperatures_are_inputs_that_a_warm_up_can_drive(fmu):
    """piston.T_land and engine.T_crankcase are inputs: set after initialization, they move
    the land pressures (ideal gas at the land temperature) and the volumetric blow-by."""
    slave = h.initialized_slave(fmu)
    try:
        h.advance(slave, h.Schedule.fixed(1.5), 0, 1080)
        land2_before, vdot_before = slave.getReal([VR["land2.p"], VR["blowby.Vdot"]])
        slave.setReal([VR["piston.T_land"], VR["engine.T_crankcase"]], [520.0, 400.0])
        land2_after, vdot_after = slave.getReal([VR["land2.p"], VR["blowby.Vdot"]])
        assert land2_after / land2_before == pytest.approx(520.0 / 470.0, rel=1e-12)
        assert vdot_after / vdot_before == pytest.approx(400.0 / 373.15, rel=1e-12)
        # A ramp that would leave the range within the step is refused; the instance goes on.
        slave.setRealInputDerivatives([VR["piston.T_land"]], [1], [1e9])
        assert h.call_status(slave.doStep, 1080 * h.STEP_1DEG, h.STEP_1DEG) == h.FMI2_ERROR
        # The refused derivative stays set (the refusal changed nothing); the master gives another.
        slave.setRealInputDerivatives([VR["piston.T_land"]], [1], [10.0])
        slave.doStep(1080 * h.STEP_1DEG, h.STEP_1DEG)
        assert math.isfinite(slave.getReal([VR["land2.p"]])[0])
    finally:
        h.dispose(slave)
