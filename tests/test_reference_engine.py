"""Checks of the SK-MDF300 reference cylinder-pressure model (examples/reference_engine.py)."""
import pathlib
import sys

import numpy as np
import pytest

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "examples"))

import reference_engine as engine  # noqa: E402

CSV_PATH = HERE / "data" / "reference_cylinder_pressure.csv"
BAR = 1.0e5


@pytest.fixture(scope="module")
def trace():
    return engine.pressure_trace(0.1)


def test_geometry():
    assert engine.DISPLACED_VOLUME == pytest.approx(299.0e-6, rel=2e-3)
    ratio = engine.cylinder_volume(180.0) / engine.cylinder_volume(0.0)
    assert ratio == pytest.approx(engine.COMPRESSION_RATIO, rel=1e-12)
    assert engine.cylinder_volume(0.0) == pytest.approx(engine.CLEARANCE_VOLUME, rel=1e-12)


def test_grid(trace):
    theta, p = trace
    assert theta.size == 7200 and p.shape == theta.shape
    assert theta[0] == 0.0 and theta[-1] == pytest.approx(719.9)


def test_imep(trace):
    assert 5.0 * BAR <= engine.imep(*trace) <= 5.6 * BAR


def test_peak_pressure_and_angle(trace):
    theta, p = trace
    assert 70.0 * BAR <= p.max() <= 80.0 * BAR
    assert 0.0 <= theta[np.argmax(p)] <= 20.0


def test_positive_and_continuous_including_wrap(trace):
    _, p = trace
    assert np.all(p > 0.0)
    jumps = np.abs(np.diff(np.append(p, p[0])))  # last element is the 719.9 -> 0 wrap
    assert jumps.max() < 1.5 * BAR


def test_gas_exchange_pressure(trace):
    theta, p = trace
    open_part = p[(theta >= 200.0) & (theta <= 520.0)]
    assert open_part.min() >= 0.85 * BAR and open_part.max() <= 1.3 * BAR


def test_trapped_mass():
    assert 0.25e-3 <= engine.trapped_mass() <= 0.40e-3


def test_cylinder_pressure_interpolation(trace):
    theta, p = trace
    assert engine.cylinder_pressure(0.0) == pytest.approx(p[0])
    assert engine.cylinder_pressure(720.0) == pytest.approx(p[0])
    assert engine.cylinder_pressure(-360.0) == pytest.approx(p[3600])
    assert engine.cylinder_pressure(719.95) == pytest.approx(0.5 * (p[-1] + p[0]))
    values = engine.cylinder_pressure(np.array([10.0, 730.0, -710.0]))
    np.testing.assert_allclose(values, p[100], rtol=1e-12)


def test_checked_in_csv_matches_regenerated(trace):
    assert CSV_PATH.read_text().splitlines()[0] == "crank_angle_deg,p_cyl_pa"
    data = np.loadtxt(CSV_PATH, delimiter=",", skiprows=1)
    theta, p = trace
    assert data.shape == (7200, 2)
    np.testing.assert_allclose(data[:, 0], theta, rtol=0, atol=1e-9)
    np.testing.assert_allclose(data[:, 1], p, rtol=1e-6)
