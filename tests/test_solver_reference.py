"""The FMU's integrator against an independent library solver on the same model.

scipy's Radau IIA (order 5, its own Newton iteration, finite-difference Jacobian and
error control) integrates the ring-pack right-hand side exported by the packaged
binary (`ringpack_diagnostic_rhs`, the exact function the FMU integrates) over the first
reference cycle. The FMU, driven through fmpy at 0.1-degree steps with the same
piecewise-linear cylinder pressure (value and derivative at each point), must agree:
its own Rosenbrock integrator is the only difference.

At the default tolerance the comparison allows each sample a time shift of up to
SHIFT_DEGREES: the land pressures have steep fronts (land 3 rises by 0.12 bar a degree
at 49-51 degrees, where ring 2 lifts), and there a phase error of 0.2-0.3 degree, which
is what a tolerance of 1e-4 leaves in the timing of a ring's landing, is a 2 % difference
sample by sample. Measured over tolerances from 5e-5 to 1.3e-4, with and without the
solver's oil-layer step limit: 0.6 % to 1.96 % of the peak sample by sample, depending on
the tolerance's last digit, and 0.10 % to 0.42 % within 0.3 degree. At 1e-7 the two agree
sample by sample.
"""
import ctypes
import pathlib
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from scipy.integrate import solve_ivp

REPO = pathlib.Path(__file__).resolve().parents[1]
OMEGA = 3600.0 * np.pi / 30.0
CYCLE = 4.0 * np.pi / OMEGA
GAS_CONSTANT, LAND_TEMPERATURE = 287.0, 470.0
LAND2_VOLUME, LAND3_VOLUME = 0.40e-6, 0.40e-6
# State layout of the exported right-hand side (src/model/pack/state.rs): core = 5 gas masses,
# (lift, lift rate) of rings 1-3, film thickness of rings 1-3; quadratures = cylinder
# outflow, blow-by, blow-back, crevice return (kg), friction work (J), then the reporting
# quadratures: each ring's end-gap, lower-flank and upper-flank mass (kg) and the enthalpy
# leaving the cylinder (J).
CORE_STATES, QUADRATURES = 14, 18
BLOWBY_MASS = 1
# Radau counts as stalled when STALL_WINDOW right-hand-side evaluations advance it by less
# than STALL_DEGREES (healthy: about 460 evaluations a degree in the first 20 degrees).
STALL_WINDOW, STALL_DEGREES = 20000, 0.5
# Samples of the comparison: every FMU communication step (0.1 degree).
SAMPLES = 7201
SHIFT_DEGREES = 0.3


def pressure_table():
    table = np.loadtxt(REPO / "tests/data/reference_cylinder_pressure.csv", delimiter=",", skiprows=1)
    angles = np.append(table[:, 0], 720.0)
    pressures = np.append(table[:, 1], table[0, 1])
    return angles, pressures


@pytest.fixture(scope="module")
def radau_solution(fmu_path, tmp_path_factory):
    directory = tmp_path_factory.mktemp("binary")
    with zipfile.ZipFile(fmu_path) as archive:
        archive.extract("binaries/linux64/RingPack.so", directory)
    library = ctypes.CDLL(str(directory / "binaries/linux64/RingPack.so"))
    pointer = ctypes.POINTER(ctypes.c_double)
    library.ringpack_diagnostic_rhs.argtypes = [ctypes.c_double] * 5 + [pointer] * 3
    library.ringpack_diagnostic_initial_state.argtypes = [ctypes.c_double, pointer]
    core_count, quadrature_count = ctypes.c_size_t(), ctypes.c_size_t()
    assert library.ringpack_diagnostic_sizes(ctypes.byref(core_count), ctypes.byref(quadrature_count)) == 0
    core_count, quadrature_count = core_count.value, quadrature_count.value
    initial = np.zeros(core_count)
    assert library.ringpack_diagnostic_initial_state(1.013e5, initial.ctypes.data_as(pointer)) == 0
    angles, pressures = pressure_table()
    core_rate = np.zeros(core_count)
    quadrature_rate = np.zeros(quadrature_count)
    progress = {"calls": 0, "furthest": 0.0, "checked_at": 0.0}

    def rhs(time, state):
        # Fail instead of hanging when Radau stalls (its Newton iteration cannot converge
        # on a right-hand side that jumps across zero): a healthy run advances about 40
        # crank degrees per STALL_WINDOW evaluations.
        progress["calls"] += 1
        progress["furthest"] = max(progress["furthest"], time)
        if progress["calls"] % STALL_WINDOW == 0:
            advanced = np.degrees(OMEGA * (progress["furthest"] - progress["checked_at"]))
            if advanced < STALL_DEGREES:
                pytest.fail(f"scipy Radau stalled at {np.degrees(OMEGA * progress['furthest']):.4f} deg: "
                            f"{advanced:.2e} deg in the last {STALL_WINDOW} right-hand sides", pytrace=False)
            progress["checked_at"] = progress["furthest"]
        theta = OMEGA * time
        p_cyl = np.interp(np.degrees(theta) % 720.0, angles, pressures)
        core = np.ascontiguousarray(state[:core_count])
        status = library.ringpack_diagnostic_rhs(
            theta, OMEGA, p_cyl, 1.013e5, 430.0,
            core.ctypes.data_as(pointer), core_rate.ctypes.data_as(pointer), quadrature_rate.ctypes.data_as(pointer))
        assert status == 0
        return np.concatenate([core_rate, quadrature_rate])

    # Absolute tolerances from each state's size: gas masses ~1e-7 kg, lifts ~1e-5 m,
    # lift rates ~1 m/s, film thicknesses ~1e-6 m (states 11-13, after the 11 gas and lift
    # states), integrated masses ~1e-7 kg and the integrated friction work ~1 J (the
    # quadrature FRICTION_WORK, after the four masses), the nine ring masses ~1e-7 kg, the
    # enthalpy ~0.05 J (c_p T_land = 5.4e5 J/kg times 1e-7 kg) and the three face masses.
    assert (core_count, quadrature_count) == (CORE_STATES, QUADRATURES), (core_count, quadrature_count)
    scale = np.array([1e-7] * 5 + [1e-5, 1.0] * 3 + [1e-6] * 3 + [1e-7] * 4 + [1.0] + [1e-7] * 9 + [0.1] + [1e-7] * 3)
    start = np.concatenate([initial, np.zeros(quadrature_count)])
    times = np.linspace(0.0, CYCLE, SAMPLES)
    solution = solve_ivp(rhs, (0.0, CYCLE), start, method="Radau", rtol=1e-6, atol=scale * 1e-8, t_eval=times)
    assert solution.status == 0, solution.message
    return solution


def run_fmu(fmu_path, tmp_path, relative_tolerance=None):
    """One cycle through fmpy at 0.1-degree steps, returning land pressures and blow-by
    after every step."""
    description = read_model_description(fmu_path)
    references = {v.name: v.valueReference for v in description.modelVariables}
    directory = extract(fmu_path, unzipdir=str(tmp_path / f"fmu{relative_tolerance}"))
    slave = FMU2Slave(guid=description.guid, unzipDirectory=directory,
                      modelIdentifier=description.coSimulation.modelIdentifier, instanceName="reference")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.setReal([references["omega"]], [OMEGA])
    # The diagnostic right-hand side is the model without the asperity barrier, with flooded inlets and an
    # approach squeeze share of 0.1 (scipy's Radau stalls at 342 degrees on the defaults' barrier and share):
    # the FMU runs the same model.
    names = ["contact.lambda_bound", "oil.starved_inlet", "oil.approach_squeeze_share"]
    slave.setReal([references[name] for name in names], [0.0, 0.0, 0.1])
    if relative_tolerance is not None:
        slave.setReal([references["solver.relative_tolerance"], references["solver.absolute_tolerance_factor"]],
                      [relative_tolerance, relative_tolerance])
    slave.exitInitializationMode()
    angles, pressures = pressure_table()
    step = np.radians(0.1) / OMEGA
    outputs = [references[n] for n in ("land2.p", "land3.p", "blowby.mass", "groove1.p")]
    samples = [slave.getReal(outputs)]
    for k in range(7200):
        slave.setReal([references["p_cyl"]], [pressures[k]])
        slave.setRealInputDerivatives([references["p_cyl"]], [1], [(pressures[k + 1] - pressures[k]) / step])
        slave.doStep(k * step, step)
        samples.append(slave.getReal(outputs))
    slave.terminate()
    slave.freeInstance()
    return np.array(samples)


def radau_land_pressures(solution):
    land2 = solution.y[1] * GAS_CONSTANT * LAND_TEMPERATURE / LAND2_VOLUME
    land3 = solution.y[3] * GAS_CONSTANT * LAND_TEMPERATURE / LAND3_VOLUME
    blowby = solution.y[CORE_STATES + BLOWBY_MASS]
    return land2, land3, blowby


def shifted_deviation(ours, theirs, shift):
    """Largest difference of `ours` from `theirs` (relative to the peak of `theirs`) when
    each sample may be compared with any of `theirs` within `shift` samples."""
    best = np.full(len(theirs), np.inf)
    for offset in range(-shift, shift + 1):
        index = np.clip(np.arange(len(theirs)) + offset, 0, len(theirs) - 1)
        best = np.minimum(best, np.abs(ours - theirs[index]))
    return np.max(best) / np.max(theirs)


def test_shifted_deviation_by_hand():
    ramp = np.array([0.0, 0.0, 1.0, 2.0, 2.0])
    late = np.array([0.0, 0.0, 0.0, 1.0, 2.0])
    assert shifted_deviation(late, ramp, 0) == pytest.approx(0.5)
    assert shifted_deviation(late, ramp, 1) == 0.0
    assert shifted_deviation(late + 0.1, ramp, 1) == pytest.approx(0.05)


# Measured at the default tolerance (ROS2S, 1e-3): 0.12 % (land 2) and 0.47 % (land 3) of the
# peak within 0.3 degree; at 1e-7, 0.001 % sample by sample. The FMU converges to the Radau
# solution as its tolerance tightens.
@pytest.mark.parametrize("relative_tolerance, shift_degrees, allowed", [(None, SHIFT_DEGREES, 0.008), (1e-7, 0.0, 0.001)])
def test_fmu_integrator_agrees_with_scipy_radau(radau_solution, fmu_path, tmp_path, relative_tolerance,
                                                shift_degrees, allowed):
    land2, land3, blowby = radau_land_pressures(radau_solution)
    fmu = run_fmu(fmu_path, tmp_path, relative_tolerance)
    assert fmu.shape[0] == SAMPLES == len(land2)
    shift = round(shift_degrees / 0.1)
    for name, ours, theirs in (("land2.p", fmu[:, 0], land2), ("land3.p", fmu[:, 1], land3)):
        deviation = shifted_deviation(ours, theirs, shift)
        assert deviation < allowed, f"{name}: max deviation {deviation:.2e} of the peak within {shift_degrees} degree"
    assert fmu[-1, 2] == pytest.approx(blowby[-1], rel=allowed), "first-cycle blow-by"
    assert blowby[-1] > 1e-7, "gas must reach the crankcase"
