"""The shell series (twin.wall.shell) against the ring in the ring's limit and closed forms."""

import numpy as np
import pytest
from scipy.integrate import quad

from twin.wall.parameters import Footprint, Wall
from twin.wall.ring import Ring, ring_response
from twin.wall.shell import ShellSeries, strain_rows


def line_loads(series, angles, per_length=1.0):
    """Amplitudes of inward line loads along the whole length at the given angles."""
    L = series.wall.length_m
    fp = Footprint(length_m=L, half_width_m=1e-5)
    total = 0.0
    for a in angles:
        total = total + series.amplitudes(series.load_coefficients(0.0, a, fp))[0] * per_length * L
    return total


def ring_of(wall):
    """The ring of unit axial length in plane strain: EI = D, EA = C."""
    return Ring(wall.radius_m, wall.bending_rigidity_Nm, wall.membrane_rigidity_N_per_m)


def test_short_cylinder_under_eight_line_loads_is_the_ring():
    # R = 1 m, h = 20 mm (R/h = 50), L = 4 m. Eight loads excite only n = 8, 16, ...: the axial
    # membrane coupling of mode (m, n) against its ring bending is about
    # 12 (lambda R)^4 (R/h)^2 / (n^4 (n^2 - 1)^2) = 7e-4 for m = 1, n = 8, and the end supports'
    # disturbance of an 8-lobed shape decays within about (R / n^2) sqrt(R/h) = 0.1 m of the ends:
    # at mid-length the 4 m tube is rings.
    wall = Wall(radius_m=1.0, length_m=4.0, thickness_m=0.02, youngs_modulus_Pa=70e9,
                poisson_ratio=0.3)
    series = ShellSeries.build(wall, axial_modes=200, circumferential_modes=64)
    angles = np.pi / 4 * np.arange(8)
    amp = line_loads(series, angles)
    theta = np.linspace(0.0, np.pi / 4, 5)
    w_shell = series.displacements(amp, np.zeros(5), theta)[:, 2]
    w_ring = ring_response(ring_of(wall), angles, np.ones(8), np.zeros(8), theta).radial_m
    # under a load (theta = 0) and midway between two (pi/8), and everywhere against the peak
    assert w_shell[[0, 2, 4]] == pytest.approx(w_ring[[0, 2, 4]], rel=0.03)
    assert np.max(np.abs(w_shell - w_ring)) < 0.01 * np.max(np.abs(w_ring))


def test_long_cylinder_pinched_is_the_ring():
    # the pinched ring's n = 2 needs a long tube: its end disturbance decays over about
    # (R / 4) sqrt(R/h) = 1.8 m (R = 1 m, h = 20 mm), so L = 80 m keeps mid-length a ring
    wall = Wall(radius_m=1.0, length_m=80.0, thickness_m=0.02, youngs_modulus_Pa=70e9,
                poisson_ratio=0.3)
    series = ShellSeries.build(wall, axial_modes=400, circumferential_modes=64)
    amp = line_loads(series, [0.0, np.pi])
    theta = np.array([0.0, np.pi / 2])
    w_shell = series.displacements(amp, np.zeros(2), theta)[:, 2]
    w_ring = ring_response(ring_of(wall), [0.0, np.pi], [1.0, 1.0], [0.0, 0.0], theta).radial_m
    assert w_shell == pytest.approx(w_ring, rel=0.03)
    # and the classical diameter change (pi/4 - 2/pi) P R^3 / D, extension aside
    assert -2 * w_shell[0] == pytest.approx(
        (np.pi / 4 - 2 / np.pi) / wall.bending_rigidity_Nm, rel=0.01)


def test_uniform_pressure_is_the_membrane_hoop():
    # a pressure all round and all along a long tube: w = -p R^2 / (E h) at mid-length (the
    # ends' bending layer decays within a few sqrt(R h))
    wall = Wall(radius_m=0.7, length_m=8.0, thickness_m=0.01, youngs_modulus_Pa=70e9,
                poisson_ratio=0.33)
    series = ShellSeries.build(wall, axial_modes=200, circumferential_modes=4)
    p = 1.0e5
    total = p * 2 * np.pi * 0.7 * 8.0
    fp = Footprint(length_m=8.0, half_width_m=np.pi * 0.7)
    amp = series.amplitudes(series.load_coefficients(0.0, 0.0, fp))[0] * total
    w = series.displacements(amp, [0.0, 0.0], [0.0, 2.0])[:, 2]
    assert w == pytest.approx(np.full(2, -p * 0.7**2 / (70e9 * 0.01)), rel=1e-3)
    sigma = series.stresses(amp, [0.0], [1.0])[0]
    # hoop stress p R / h on average; the exact metric's strain w / (R + z) makes the inner
    # surface the more stressed, by about h / R
    assert sigma[:, 1].mean() == pytest.approx(-p * 0.7 / 0.01, rel=2e-3)
    assert 1.0 < sigma[0, 1] / sigma[1, 1] < 1.0 + 2 * 0.01 / 0.7
    # no axial force (u free): what is left is nu times the hoop strain's variation through h
    assert np.max(np.abs(sigma[:, 0])) < 0.005 * p * 0.7 / 0.01
    assert abs(sigma[:, 0].mean()) < 1e-4 * p * 0.7 / 0.01


def test_closely_spaced_frames_are_a_smeared_ring():
    # frames every 0.1 m on the short tube of the ring-limit test, each with E I_f / spacing = D
    # and E A_f / spacing = C / 2: under 8 line loads the framed tube is the ring of EI = 2 D,
    # EA = 1.5 C (the frames' coupling per harmonic, twin.wall.shell._frame_operators), at a
    # frame and midway between two; without the frames it is twice as soft
    from twin.wall.parameters import Frame

    E, nu, h, spacing = 70e9, 0.3, 0.02, 0.1
    D = E * h**3 / (12 * (1 - nu * nu))
    C = E * h / (1 - nu * nu)
    stations = np.arange(-1.8, 1.8 + 1e-9, spacing)
    frames = tuple(Frame(float(x), 0.5 * C * spacing / E, D * spacing / E) for x in stations)
    wall = Wall(1.0, 4.0, h, E, nu, frames=frames)
    series = ShellSeries.build(wall, axial_modes=200, circumferential_modes=64)
    angles = np.pi / 4 * np.arange(8)
    amp = line_loads(series, angles)
    along = np.linspace(0.0, spacing, 5)
    w = series.displacements(amp, along, np.zeros(5))[:, 2]
    smeared = Ring(1.0, 2 * D, 1.5 * C)
    w_ring = ring_response(smeared, angles, np.ones(8), np.zeros(8), [0.0]).radial_m[0]
    assert w == pytest.approx(np.full(5, w_ring), rel=0.02)


def test_rigid_motions_have_no_strain():
    # Flügge's kinematics: the translation (W, V) = (1, -1) at n = 1, lambda = 0, and the
    # rotation about the axis (V at n = 0) strain nothing at any depth
    R = 0.7
    for z in (-0.01, 0.0, 0.006):
        B = strain_rows(0.0, 1, z, R)
        assert B @ np.array([0.0, -1.0, 1.0]) == pytest.approx(np.zeros(3), abs=1e-15)
        B0 = strain_rows(0.0, 0, z, R)
        assert B0 @ np.array([0.0, 1.0, 0.0]) == pytest.approx(np.zeros(3), abs=1e-15)


def test_maxwell_betti_between_pads():
    # the radial displacement at pad i from a unit normal force at pad j equals that at j from
    # one at i (the flexibility is symmetric), also across different axial stations
    wall = Wall(0.7, 4.0, 0.012, 70e9, 0.33)
    series = ShellSeries.build(wall, 120, 120)
    fp = Footprint.uniform()
    points = [(0.0, 0.3), (0.4, 2.0), (-0.9, 4.0)]
    amp = [series.amplitudes(series.load_coefficients(x, a, fp)) for x, a in points]
    for i, (xi, ai) in enumerate(points):
        for j, (xj, aj) in enumerate(points):
            w_ij = series.displacements(amp[j][0], [xi], [ai])[0, 2]
            w_ji = series.displacements(amp[i][0], [xj], [aj])[0, 2]
            assert w_ij == pytest.approx(w_ji, rel=1e-9)


@pytest.mark.parametrize("fp", [Footprint.uniform(0.16, 0.125),
                                Footprint.strip(0.16, 0.031, 0.125, offset_m=0.01),
                                Footprint.strip(0.16, 0.07, 0.125)])
def test_footprint_transforms_against_quadrature(fp):
    b, c = fp.half_width_m, fp.offset_m
    A = 1.0 / quad(lambda s: 1 - fp.curvature * (s - c) ** 2, c - b, c + b)[0]
    for k in (0.0, 1.0, 9.0, 40.0, 300.0):
        direct = quad(lambda s, k=k: A * (1 - fp.curvature * (s - c) ** 2) * np.cos(k * (s - c)),
                      c - b, c + b, limit=200, epsabs=1e-14)[0]
        assert fp.circumferential_transform(k) == pytest.approx(direct, rel=1e-9, abs=1e-12)
        ax = quad(lambda x, k=k: np.cos(k * x) / fp.length_m, -fp.length_m / 2, fp.length_m / 2,
                  limit=200)[0]
        assert fp.axial_transform(k) == pytest.approx(ax, rel=1e-9, abs=1e-12)


def test_pad_beyond_the_ends_is_refused():
    series = ShellSeries.build(Wall(0.7, 1.0, 0.01, 70e9), 10, 10)
    with pytest.raises(ValueError, match="beyond the part's ends"):
        series.load_coefficients(0.45, 0.0, Footprint.uniform())
    with pytest.raises(ValueError, match="thickness_m"):
        Wall(0.7, 1.0, 0.5, 70e9)
