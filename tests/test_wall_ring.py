"""The thin ring's Fourier series (twin.wall.ring) against Roark's closed forms."""

import numpy as np
import pytest

from twin.wall.ring import Ring, equal_loads_deflection, ring_response

RING = Ring(radius_m=0.7, bending_rigidity=2.0e4, extensional_rigidity=1.0e18)  # inextensible
UNIT = 0.7**3 / 2.0e4  # R^3 / EI [m/N]


def test_pinched_ring_diameter_changes():
    # two opposite inward loads P: the loaded diameter shortens by (pi/4 - 2/pi) P R^3 / EI and
    # the other lengthens by (2/pi - 1/2) P R^3 / EI (Roark, Table 9.2 case 1)
    quarter = [0.0, np.pi / 2, np.pi, 1.5 * np.pi]
    r = ring_response(RING, [0.0, np.pi], [1.0, 1.0], [0.0, 0.0], quarter)
    loaded = -(r.radial_m[0] + r.radial_m[2]) / UNIT
    other = (r.radial_m[1] + r.radial_m[3]) / UNIT
    assert loaded == pytest.approx(np.pi / 4 - 2 / np.pi, rel=1e-6)
    assert loaded == pytest.approx(0.14868, rel=0.005)  # the issue's figure
    assert other == pytest.approx(2 / np.pi - 0.5, rel=1e-6)
    # the bending moment under a load: P R / pi (Roark: M_A = 0.3183 P R); the series of a
    # point load converges as 1/M there
    assert abs(r.bending_moment_Nm[0]) == pytest.approx(0.7 / np.pi, rel=1e-3)


@pytest.mark.parametrize("n", [2, 3, 4, 8, 12])
def test_equal_radial_loads_castigliano(n):
    # deflection under each of n equal loads: (t + sin t cos t) / (4 sin^2 t) - 1 / (2 t),
    # t = pi / n (Castigliano on the sector between two loads)
    t = np.pi / n
    closed = (t + np.sin(t) * np.cos(t)) / (4 * np.sin(t) ** 2) - 1 / (2 * t)
    angles = 2 * np.pi * np.arange(n) / n + 0.3
    r = ring_response(RING, angles, np.ones(n), np.zeros(n), angles)
    assert -r.radial_m / UNIT == pytest.approx(np.full(n, closed), rel=1e-6)
    assert equal_loads_deflection(n) == pytest.approx(closed, rel=1e-12)


def test_eight_loads_the_issues_figure():
    angles = np.pi / 4 * np.arange(8)
    r = ring_response(RING, angles, np.ones(8), np.zeros(8), angles)
    assert -r.radial_m[0] / UNIT == pytest.approx(6.92e-4, rel=0.005)
    # 107 times less than the pinched ring's deflection under each load
    pinched = ring_response(RING, [0.0, np.pi], [1.0, 1.0], [0.0, 0.0], [0.0]).radial_m[0]
    assert pinched / r.radial_m[0] == pytest.approx(107.3, rel=0.005)


def test_patches_that_tile_the_ring_are_a_uniform_pressure():
    # 8 loads P each spread over 2 pi / 8: a uniform pressure q = P / (R pi / 4): pure breathing
    # w = -q R^2 / EA, no bending
    ring = Ring(0.7, 2.0e4, 3.0e8)
    angles = np.pi / 4 * np.arange(8)
    theta = np.linspace(0, 2 * np.pi, 37)
    r = ring_response(ring, angles, np.full(8, 1000.0), np.zeros(8), theta,
                      half_angle_rad=np.pi / 8, modes=2000)
    q = 1000.0 / (0.7 * np.pi / 4)
    assert r.radial_m == pytest.approx(np.full(37, -q * 0.7**2 / 3.0e8), rel=1e-9)
    assert np.max(np.abs(r.bending_moment_Nm)) < 1e-9 * q * 0.7**2
    assert r.hoop_force_N == pytest.approx(np.full(37, -q * 0.7), rel=1e-9)


def test_reciprocity_of_radial_and_tangential_loads():
    # Maxwell-Betti: the radial displacement at A from a tangential force at B equals the
    # tangential displacement at B from a radial (outward) force at A; loads out of balance are
    # balanced by a uniform body force in both cases, which keeps the flexibility symmetric
    a, b = 0.4, 2.1
    ring = Ring(0.7, 2.0e4, 3.0e8)
    from_tangential = ring_response(ring, [b], [0.0], [1.0], [a]).radial_m[0]
    from_radial = ring_response(ring, [a], [-1.0], [0.0], [b]).tangential_m[0]
    assert from_tangential == pytest.approx(from_radial, rel=1e-9)


def test_bad_ring_is_refused():
    with pytest.raises(ValueError, match="bending_rigidity"):
        Ring(0.7, 0.0, 1.0)
    with pytest.raises(ValueError, match="n >= 2"):
        equal_loads_deflection(1)
