"""Reference cylinder-pressure model of the SOKAN SK-MDF300 diesel engine.

Input for the RingPack examples and tests (it is not part of the FMU). The
engine comes from Hernandez-Comas et al., Lubricants 2021, 9, 25, Table 2:
one cylinder, bore 78 mm, stroke 62.57 mm, 299 cm^3, compression ratio 20,
naturally aspirated direct-injection diesel, 9 N m at 3600 rpm. The 104 mm
connecting rod and the zero pin offset come from the project input data.

Conventions: crank angle theta in degrees, 0 = firing TDC, one 4-stroke cycle
is 0..720 deg (expansion 0..180, exhaust 180..360, intake 360..540,
compression 540..720). SI units throughout (m, m^3, Pa, J, K, kg).

Kinematics: piston pin height above the crank centre
y = r cos(theta) + sqrt(l^2 - (r sin theta)^2), r = stroke / 2, and
V = V_clearance + A_piston (y_TDC - y), V_clearance = V_displaced / (CR - 1).

Closed cycle (inlet valve closing, IVC = 575 deg, 35 deg after intake BDC, to
exhaust valve opening, EVO = 135 deg, 45 deg before expansion BDC; the paper
gives no valve timing, these are typical values for small high-speed diesels):
single zone, dp/dtheta = ((gamma - 1) dQ/dtheta - gamma p dV/dtheta) / V with
constant gamma = 1.33 (mean value for the closed diesel cycle, Heywood 1988).
With constant gamma it integrates exactly to
p V^gamma = p_IVC V_IVC^gamma + (gamma - 1) * integral(V^(gamma - 1) dQ),
evaluated by the trapezoidal rule on a 0.01 deg grid. State at IVC: 1.0 bar,
330 K (naturally aspirated, air warmed by the intake port and walls). Q is
the net apparent heat release: wall heat loss, incomplete combustion and
blow-by mass loss are lumped into it, as in a heat-release analysis with a
constant gamma. Q follows a double Wiebe law (Miyamoto et al., SAE 850107),
x = 1 - exp(-a ((theta - SOC) / duration)^(m + 1)), a = 6.908 (99.9 % burned
at the end of each phase): start of combustion SOC = -5 deg (715 deg) for both
phases, premixed phase 15 deg with m = 3, diffusion phase 50 deg with m = 1.

Tuning (done here with scipy brentq, nothing hand-fitted): the total net heat
release is solved so that the 720-deg indicated mean effective pressure,
IMEP = (closed integral of p dV) / V_displaced, pumping loop included, equals
4 pi T_brake / (eta_mech V_displaced) = 5.33 bar for 9 N m with an assumed
mechanical efficiency of 0.71; the premixed fraction is solved so that the
peak pressure is 74 bar (small high-speed NA diesels at this load: 70-80 bar).

Gas exchange (open part, a smooth kinematic description, not a flow model):
levels of 1.10 bar at the end of blowdown, 1.05 bar during the exhaust stroke
and 0.97 bar during intake, joined by cosine blends (continuous value and
slope). Blowdown blends the isentropic continuation of the expansion curve
into the exhaust level between EVO and 195 deg; the exhaust level moves to
the exhaust-stroke level between 195 and 240 deg; exhaust turns into intake
across the valve overlap, 345..385 deg; from intake BDC (540 deg) to IVC the
intake level blends into the isentropic compression curve through the IVC
state. The 720-deg periodic trace is therefore C1 everywhere, including IVC,
EVO and the 720 -> 0 wrap. Trapped mass: m = p_IVC V_IVC / (R T_IVC) with
R = 287 J/(kg K), about 0.31 g.

Usage: python examples/reference_engine.py [--output CSV] [--plot PNG] writes
tests/data/reference_cylinder_pressure.csv (0.1 deg steps, Pa) and a summary.
"""
import argparse
import functools
import pathlib

import numpy as np

# Engine geometry and operating point (Table 2 of the paper, project data).
BORE = 0.078                      # m
STROKE = 0.06257                  # m
CRANK_RADIUS = STROKE / 2.0       # m
CONNECTING_ROD_LENGTH = 0.104     # m
PIN_OFFSET = 0.0                  # m (the kinematics below assume zero)
COMPRESSION_RATIO = 20.0
PISTON_AREA = np.pi / 4.0 * BORE**2                          # m^2
DISPLACED_VOLUME = PISTON_AREA * STROKE                      # m^3, 299.0 cm^3
CLEARANCE_VOLUME = DISPLACED_VOLUME / (COMPRESSION_RATIO - 1.0)  # m^3
ENGINE_SPEED_RPM = 3600.0
BRAKE_TORQUE = 9.0                # N m
MECHANICAL_EFFICIENCY = 0.71      # assumed
CYCLE_ANGLE = 720.0               # deg

# Thermodynamics and valve timing.
HEAT_CAPACITY_RATIO = 1.33
GAS_CONSTANT = 287.0              # J/(kg K)
INLET_VALVE_CLOSING = 575.0       # deg, 35 deg after intake BDC
EXHAUST_VALVE_OPENING = 135.0     # deg, 45 deg before expansion BDC
IVC_PRESSURE = 1.0e5              # Pa
IVC_TEMPERATURE = 330.0           # K

# Double-Wiebe combustion.
START_OF_COMBUSTION = 715.0       # deg, 5 deg before firing TDC
PREMIXED_DURATION = 15.0          # deg
PREMIXED_SHAPE = 3.0
DIFFUSION_DURATION = 50.0         # deg
DIFFUSION_SHAPE = 1.0
WIEBE_EFFICIENCY = 6.908          # -ln(0.001)
DIESEL_LOWER_HEATING_VALUE = 42.5e6  # J/kg, only for the report

# Gas exchange (pressures in Pa, angles in deg).
BLOWDOWN_END = 195.0
BLOWDOWN_END_PRESSURE = 1.10e5
EXHAUST_STROKE_START = 240.0
EXHAUST_PRESSURE = 1.05e5
OVERLAP_START, OVERLAP_END = 345.0, 385.0
INTAKE_PRESSURE = 0.97e5
INTAKE_BOTTOM_DEAD_CENTRE = 540.0

# Tuning targets.
TARGET_IMEP = 4.0 * np.pi * BRAKE_TORQUE / (MECHANICAL_EFFICIENCY * DISPLACED_VOLUME)
TARGET_PEAK_PRESSURE = 74.0e5     # Pa
FINE_STEP = 0.01                  # deg, closed-cycle quadrature grid
TUNING_STEP = 0.1                 # deg


def cylinder_volume(theta_deg):
    """Cylinder volume (m^3) at crank angle theta_deg (deg, 0 = firing TDC)."""
    theta = np.radians(np.asarray(theta_deg, dtype=float))
    pin_height = CRANK_RADIUS * np.cos(theta) + np.sqrt(
        CONNECTING_ROD_LENGTH**2 - (CRANK_RADIUS * np.sin(theta))**2)
    return CLEARANCE_VOLUME + PISTON_AREA * (CRANK_RADIUS + CONNECTING_ROD_LENGTH - pin_height)


def _smooth_step(x, start, end):
    """0 before start, 1 after end, cosine blend (C1) in between."""
    fraction = np.clip((x - start) / (end - start), 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * fraction))


def _wiebe(angle, duration, shape):
    progress = np.clip((angle - START_OF_COMBUSTION) / duration, 0.0, None)
    return 1.0 - np.exp(-WIEBE_EFFICIENCY * progress**(shape + 1.0))


def _isentropic_from_ivc(angle):
    """Pressure on the isentrope through the IVC state (no heat release)."""
    ratio = cylinder_volume(INLET_VALVE_CLOSING) / cylinder_volume(angle)
    return IVC_PRESSURE * ratio**HEAT_CAPACITY_RATIO


def _closed_cycle(angle, net_heat_release, premixed_fraction):
    """Single-zone pressure on a uniform grid starting at IVC (unwrapped deg)."""
    gamma = HEAT_CAPACITY_RATIO
    volume = cylinder_volume(angle)
    heat = net_heat_release * (premixed_fraction * _wiebe(angle, PREMIXED_DURATION, PREMIXED_SHAPE)
                               + (1.0 - premixed_fraction)
                               * _wiebe(angle, DIFFUSION_DURATION, DIFFUSION_SHAPE))
    weight = volume**(gamma - 1.0)
    integral = np.concatenate(([0.0], np.cumsum(0.5 * (weight[1:] + weight[:-1]) * np.diff(heat))))
    return (IVC_PRESSURE * volume[0]**gamma + (gamma - 1.0) * integral) / volume**gamma


def _trace(theta, net_heat_release, premixed_fraction):
    """Pressure (Pa) at theta (deg, 0 <= theta < 720) for given combustion parameters."""
    # Unwrapped angle running from IVC to IVC + 720 deg.
    angle = np.where(theta >= INLET_VALVE_CLOSING, theta, theta + CYCLE_ANGLE)
    count = int(round((BLOWDOWN_END + CYCLE_ANGLE - INLET_VALVE_CLOSING) / FINE_STEP))
    fine = INLET_VALVE_CLOSING + FINE_STEP * np.arange(count + 1)
    closed = np.interp(angle, fine, _closed_cycle(fine, net_heat_release, premixed_fraction))
    c = CYCLE_ANGLE  # open-cycle angles below are shifted into the unwrapped range
    exhaust_and_intake = (BLOWDOWN_END_PRESSURE
                          + (EXHAUST_PRESSURE - BLOWDOWN_END_PRESSURE)
                          * _smooth_step(angle, c + BLOWDOWN_END, c + EXHAUST_STROKE_START)
                          + (INTAKE_PRESSURE - EXHAUST_PRESSURE)
                          * _smooth_step(angle, c + OVERLAP_START, c + OVERLAP_END))
    ivc_weight = _smooth_step(angle, c + INTAKE_BOTTOM_DEAD_CENTRE, c + INLET_VALVE_CLOSING)
    open_cycle = (1.0 - ivc_weight) * exhaust_and_intake + ivc_weight * _isentropic_from_ivc(angle)
    blowdown_weight = _smooth_step(angle, c + EXHAUST_VALVE_OPENING, c + BLOWDOWN_END)
    return (1.0 - blowdown_weight) * closed + blowdown_weight * open_cycle


def _crank_angles(step_deg):
    return step_deg * np.arange(int(round(CYCLE_ANGLE / step_deg)))


def imep(theta, p):
    """Indicated mean effective pressure (Pa): closed 720-deg integral of p dV / V_displaced."""
    volume = cylinder_volume(theta)
    p_closed, v_closed = np.append(p, p[0]), np.append(volume, volume[0])
    work = np.sum(0.5 * (p_closed[1:] + p_closed[:-1]) * np.diff(v_closed))
    return work / DISPLACED_VOLUME


def trapped_mass():
    """Trapped gas mass at IVC (kg), ideal gas."""
    return IVC_PRESSURE * cylinder_volume(INLET_VALVE_CLOSING) / (GAS_CONSTANT * IVC_TEMPERATURE)


@functools.lru_cache(maxsize=None)
def tuned_parameters():
    """(net heat release in J, premixed fraction) meeting the IMEP and peak-pressure targets."""
    from scipy.optimize import brentq  # here, not at the top: importing it takes 0.6 s

    theta = _crank_angles(TUNING_STEP)

    def heat_for_imep(premixed_fraction):
        return brentq(lambda heat: imep(theta, _trace(theta, heat, premixed_fraction)) - TARGET_IMEP,
                      1.0, 3000.0, xtol=1e-10, rtol=1e-14)

    def peak_error(premixed_fraction):
        heat = heat_for_imep(premixed_fraction)
        return _trace(theta, heat, premixed_fraction).max() - TARGET_PEAK_PRESSURE

    premixed_fraction = brentq(peak_error, 0.02, 0.95, xtol=1e-12, rtol=1e-14)
    return heat_for_imep(premixed_fraction), premixed_fraction


def pressure_trace(step_deg=0.1):
    """(theta_deg for 0 <= theta < 720, cylinder pressure in Pa) of the tuned model."""
    theta = _crank_angles(step_deg)
    return theta, _trace(theta, *tuned_parameters())


_default_trace = functools.lru_cache(maxsize=1)(lambda: pressure_trace(0.1))


def cylinder_pressure(theta_deg):
    """Cylinder pressure (Pa) at any crank angle (deg), periodic linear interpolation."""
    theta, p = _default_trace()
    result = np.interp(np.mod(np.asarray(theta_deg, dtype=float), CYCLE_ANGLE), theta, p,
                       period=CYCLE_ANGLE)
    return float(result) if np.ndim(result) == 0 else result


def main():
    root = pathlib.Path(__file__).resolve().parent.parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=pathlib.Path,
                        default=root / "tests" / "data" / "reference_cylinder_pressure.csv")
    parser.add_argument("--plot", type=pathlib.Path, help="write a PNG of p versus crank angle")
    arguments = parser.parse_args()

    theta, p = pressure_trace(0.1)
    arguments.output.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(arguments.output, np.column_stack((theta, p)), fmt=("%.1f", "%.6f"),
               delimiter=",", header="crank_angle_deg,p_cyl_pa", comments="")

    (heat, premixed_fraction), mass, peak = tuned_parameters(), trapped_mass(), int(np.argmax(p))
    peak_temperature = p[peak] * cylinder_volume(theta[peak]) / (mass * GAS_CONSTANT)
    fuel = heat / DIESEL_LOWER_HEATING_VALUE
    print(f"wrote {arguments.output} ({theta.size} rows)")
    print(f"IMEP (720 deg)      {imep(theta, p) / 1e5:.4f} bar (target {TARGET_IMEP / 1e5:.4f})")
    print(f"peak pressure       {p[peak] / 1e5:.3f} bar at {theta[peak]:.1f} deg ATDC")
    print(f"trapped mass (IVC)  {mass * 1e3:.4f} g")
    print(f"net heat release    {heat:.2f} J, premixed fraction {premixed_fraction:.4f}")
    print(f"fuel at LHV         {fuel * 1e6:.3f} mg/cycle, air-fuel ratio {mass / fuel:.1f}")
    print(f"peak mean gas temp. {peak_temperature:.0f} K; p at EVO {cylinder_pressure(EXHAUST_VALVE_OPENING) / 1e5:.3f} bar")

    if arguments.plot is not None:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        figure, axis = plt.subplots(figsize=(8, 4.5), layout="tight")
        axis.plot(theta, p / 1e5)
        axis.set(xlabel="crank angle [deg, 0 = firing TDC]", ylabel="cylinder pressure [bar]",
                 xlim=(0, CYCLE_ANGLE), xticks=np.arange(0, 721, 90),
                 title="SK-MDF300 reference cylinder pressure, 3600 rpm, 9 N m")
        axis.grid(True, alpha=0.4)
        arguments.plot.parent.mkdir(parents=True, exist_ok=True)
        figure.savefig(arguments.plot, dpi=120)
        print(f"wrote {arguments.plot}")


if __name__ == "__main__":
    main()
