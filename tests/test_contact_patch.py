"""The felt patch (twin.contact.patch, felt, table) against closed forms and second methods."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.optimize import brentq

from twin import contact
from twin.contact import models
from twin.contact.felt import Felt
from twin.contact.patch import (
    Pad,
    felt_patch,
    felt_patch_at_approach,
    max_normal_force_N,
    torsion_integral,
)
from twin.contact.table import PatchTable

R = 0.7          # the paper's part radius [m]
FELT = Felt()    # E = 10 MPa over 5 mm: k = 2e9 Pa/m
K = 10e6 / 0.005


def test_package_keeps_every_model_name():
    for name in ("CONTACT_MODELS", "ContactModel", "cone_margin", "cone_use", "contact_model",
                 "description_matrices", "wrench_basis"):
        assert getattr(contact, name) is getattr(models, name)


@pytest.mark.parametrize("force", [500.0, 3000.0, 9009.0, 30000.0, 62595.0])
def test_centred_flat_pad_is_the_winkler_strip(force):
    # a = (3 R F / (2 L k))^(1/3), peak k a^2 / (2 R), approach a^2 / (2 R) while a < W/2
    a = (3 * R * force / (2 * 0.160 * K)) ** (1 / 3)
    assert a < 0.0625
    r = felt_patch(force, R)
    assert r.width_m[0] == pytest.approx(2 * a, rel=1e-6)
    assert r.peak_pressure_Pa[0] == pytest.approx(K * a * a / (2 * R), rel=1e-6)
    assert r.max_compression_m[0] == pytest.approx(a * a / (2 * R), rel=1e-6)
    assert r.area_m2[0] == pytest.approx(2 * a * 0.160, rel=1e-6)
    assert r.length_m[0] == pytest.approx(0.160, rel=1e-12)
    assert np.all(np.abs(r.centre_of_pressure_m) < 1e-12)
    assert not r.spans_width[0]


def test_the_issues_numbers():
    # 2 t example's 9 kN pad: central strip about 62 mm, peak about 1.4 MPa
    r = felt_patch([9009.0, 62595.0], R)
    assert abs(r.width_m[0] - 0.062) < 0.001
    assert abs(r.peak_pressure_Pa[0] - 1.4e6) < 0.05e6
    # 15 t example's clamp 3: nearly the whole width (118 mm), peak near 5 MPa, 2.5 mm
    assert abs(r.width_m[1] - 0.118) < 0.001
    assert abs(r.peak_pressure_Pa[1] - 5.0e6) < 0.05e6
    assert abs(r.centre_compression_m[1] - 0.0025) < 0.00005
    assert r.edge_compression_m[1, 0] == 0.0  # the circumferential edges just clear


def test_wider_than_the_pad_is_a_clipped_parabola():
    # past a = W/2 the strip is clipped: F = k L (2 d b - 2 b^3 / (3 * 2R)), b = W/2
    force = 90000.0
    b = 0.0625
    d = (force / (K * 0.160) + b**3 / (3 * R)) / (2 * b)
    r = felt_patch(force, R)
    assert r.spans_width[0]
    assert r.width_m[0] == pytest.approx(0.125, rel=1e-12)
    assert r.max_compression_m[0] == pytest.approx(d, rel=1e-9)
    assert r.edge_compression_m[0, 0] == pytest.approx(d - b * b / (2 * R), rel=1e-9)


def test_uniform_circular_patch_torsion_limit():
    # M = (2/3) mu F r for uniform pressure on a disc (Gauss in radius, uniform in angle)
    radius, force, mu = 0.05, 8000.0, 0.4
    rho, w_rho = np.polynomial.legendre.leggauss(12)
    rho, w_rho = 0.5 * radius * (rho + 1), 0.5 * radius * w_rho
    phi = 2 * np.pi * np.arange(64) / 64
    rr, pp = np.meshgrid(rho, phi, indexing="ij")
    nodes = np.stack([rr * np.cos(pp), rr * np.sin(pp)], axis=-1).reshape(-1, 2)
    weights = (np.outer(w_rho * rho, np.full(64, 2 * np.pi / 64))).ravel()
    pressure = np.full(len(weights), force / (np.pi * radius**2))
    assert np.sum(weights * pressure) == pytest.approx(force, rel=1e-12)
    moment = mu * torsion_integral(nodes, weights, pressure, np.zeros(2))
    assert moment == pytest.approx(2 / 3 * mu * force * radius, rel=1e-12)


def test_conforming_pad_uniform_rectangle_torsion_length():
    # e = (1/A) iint |r| dA over the rectangle 2A x 2B (closed form of the integral)
    A, B = 0.080, 0.0625
    d = math.hypot(A, B)
    quarter = (2 * A * B * d + A**3 * math.log((B + d) / A) + B**3 * math.log((A + d) / B)) / 6
    e = 4 * quarter / (4 * A * B)
    r = felt_patch(20000.0, R, Pad(radius_m=R))
    assert r.mean_pressure_Pa[0] == pytest.approx(r.peak_pressure_Pa[0], rel=1e-12)
    assert r.torsion_length_m[0] == pytest.approx(e, rel=1e-4)
    r = felt_patch(20000.0, R, Pad(radius_m=R), nodes_u=12, nodes_s=8)
    assert r.torsion_length_m[0] == pytest.approx(e, rel=1e-6)
    assert r.torsional_capacity_Nm(0.4)[0] == pytest.approx(0.4 * e * 20000.0, rel=1e-6)


def test_adapt_angle_rolls_the_strip():
    # delta = d + alpha s - s^2 / 2R: the vertex, and so the strip, moves to s = alpha R
    alpha = np.array([-0.03, 0.01, 0.04])
    r = felt_patch(9009.0, R, adapt_rad=alpha)
    centred = felt_patch(9009.0, R)
    assert r.centre_of_pressure_m[:, 1] == pytest.approx(alpha * R, rel=1e-9)
    assert r.width_m == pytest.approx(np.full(3, centred.width_m[0]), rel=1e-9)
    assert r.peak_pressure_Pa == pytest.approx(np.full(3, centred.peak_pressure_Pa[0]), rel=1e-9)


def test_tilted_conforming_pad_trapezoid():
    # p = k (d - beta u): u_c = -beta L^2 / (12 d), d = F / (k L W), while all in contact
    force, beta = 20000.0, 0.004
    d = force / (K * 0.160 * 0.125)
    r = felt_patch(force, R, Pad(radius_m=R), tilt_rad=beta)
    assert r.centre_of_pressure_m[0, 0] == pytest.approx(-beta * 0.160**2 / (12 * d), rel=1e-9)
    assert r.peak_pressure_Pa[0] == pytest.approx(K * (d + beta * 0.080), rel=1e-9)
    # rocking stiffness about the centre of pressure (parallel axes): k (W L^3 / 12 + A u_c^2)
    u_c = -beta * 0.160**2 / (12 * d)
    assert r.rocking_stiffness_Nm_per_rad[0, 1] == pytest.approx(
        K * (0.125 * 0.160**3 / 12 + 0.02 * u_c**2), rel=1e-9)


def test_tilted_flat_pad_centre_of_pressure():
    # each station u is a strip of half-width sqrt(2R (d - beta u)): q(u) ~ (d - beta u)^(3/2)
    force, beta = 9009.0, 0.003
    c = 1 / (2 * R)
    x = lambda dd: (dd - beta * 0.08, dd + beta * 0.08)

    def total(dd):
        x1, x2 = x(dd)
        return 4 / 3 * K * c**-0.5 * 0.4 * (x2**2.5 - x1**2.5) / beta

    dd = brentq(lambda v: total(v) - force, beta * 0.08 + 1e-12, 0.004, xtol=1e-16)
    x1, x2 = x(dd)
    moment = (dd * 0.4 * (x2**2.5 - x1**2.5) - 2 / 7 * (x2**3.5 - x1**3.5)) / beta**2
    u_c = moment / (0.4 * (x2**2.5 - x1**2.5) / beta)
    r = felt_patch(force, R, tilt_rad=beta, nodes_u=8)
    assert r.approach_m[0] == pytest.approx(dd, rel=1e-8)
    assert r.centre_of_pressure_m[0, 0] == pytest.approx(u_c, rel=1e-6)
    assert math.sqrt(2 * R * x2) < 0.0625  # the strip stays inside the pad: the closed form holds


def test_stiffening_felt_against_a_one_dimensional_integral():
    felt = Felt(stiffening=8.0)
    force = 30000.0
    r = felt_patch(force, R, felt=felt)
    d = r.approach_m[0]
    a = math.sqrt(2 * R * d)

    def p(s):
        return felt.pressure(np.array(d - s * s / (2 * R)))

    integral = 0.160 * quad(p, -a, a, epsabs=0, epsrel=1e-13)[0]
    assert integral == pytest.approx(force, rel=1e-9)
    # the tangent modulus of the law: E_0 + b p
    strain = 0.2
    assert felt.tangent(np.array(strain * 0.005)) * 0.005 == pytest.approx(
        10e6 + 8.0 * felt.pressure(np.array(strain * 0.005)), rel=1e-12)
    assert felt.compression(felt.pressure(np.array(0.0012))) == pytest.approx(0.0012, rel=1e-12)


def test_normal_stiffness_is_the_derivative_of_the_force():
    for kwargs in ({}, {"adapt_rad": 0.02, "tilt_rad": -0.005}, {"felt": Felt(stiffening=5.0)}):
        r = felt_patch(20000.0, R, **kwargs)
        h = 1e-8
        up = felt_patch_at_approach(r.approach_m + h, R, **kwargs).normal_force_N
        down = felt_patch_at_approach(r.approach_m - h, R, **kwargs).normal_force_N
        assert r.normal_stiffness_N_per_m[0] == pytest.approx((up - down)[0] / (2 * h), rel=1e-5)


def test_torsional_stiffness_of_a_full_rectangle():
    # (G / t) J, J = A (L^2 + W^2) / 12 when the whole conforming pad touches
    felt = Felt(shear_modulus_Pa=2e6)
    r = felt_patch(20000.0, R, Pad(radius_m=R), felt=felt)
    J = 0.160 * 0.125 * (0.160**2 + 0.125**2) / 12
    assert r.torsional_stiffness_Nm_per_rad[0] == pytest.approx(2e6 / 0.005 * J, rel=1e-9)
    assert r.tangential_stiffness_N_per_m[0] == pytest.approx(2e6 / 0.005 * 0.02, rel=1e-9)


def test_max_normal_force_is_the_inverse_of_the_peak_pressure():
    # closed form for the centred strip: F = 2 L k a^3 / (3 R), a = sqrt(2 R p / k)
    p = 1.4e6
    a = math.sqrt(2 * R * p / K)
    assert max_normal_force_N(p, R)[0] == pytest.approx(2 * 0.160 * K * a**3 / (3 * R), rel=1e-9)
    for kwargs in ({"adapt_rad": 0.03, "tilt_rad": 0.01}, {"felt": Felt(stiffening=6.0)}):
        f = max_normal_force_N(p, R, **kwargs)
        assert felt_patch(f, R, **kwargs).peak_pressure_Pa[0] == pytest.approx(p, rel=1e-9)
    # capped by the felt's allowed compression (2.5 mm) when the skin allows more
    capped = max_normal_force_N(50e6, R)
    assert felt_patch(capped, R).max_compression_m[0] == pytest.approx(0.0025, rel=1e-9)


@settings(max_examples=40, deadline=None)
@given(
    force=st.floats(10.0, 60000.0),
    alpha=st.floats(-0.1, 0.1),
    beta=st.floats(-0.03, 0.03),
    radius=st.sampled_from([None, 0.5, 0.7, 2.0]),
    stiffening=st.sampled_from([0.0, 4.0]),
)
def test_patch_properties(force, alpha, beta, radius, stiffening):
    pad = Pad(radius_m=radius)
    felt = Felt(stiffening=stiffening)
    try:
        r = felt_patch(force, R, pad, felt, alpha, beta)
    except ValueError as exc:  # the felt would be compressed through: a clear refusal
        assert "through its" in str(exc)
        return
    # the quadrature's pressure integrates to the force; the peak bounds the mean
    assert np.sum(r.weights_m2 * r.pressure_Pa) == pytest.approx(force, rel=1e-4)
    assert r.peak_pressure_Pa[0] >= r.mean_pressure_Pa[0] * (1 - 1e-9)
    assert np.max(r.pressure_Pa) <= r.peak_pressure_Pa[0] * (1 + 1e-9)
    # the patch lies on the pad; e is at most the half diagonal
    assert 0 < r.area_m2[0] <= pad.area_m2 * (1 + 1e-12)
    assert np.all(np.abs(r.centre_of_pressure_m[0]) <= [0.080, 0.0625])
    assert 0 < r.torsion_length_m[0] <= math.hypot(0.160, 0.125)
    # the twisting centre minimises the torsion integral: not beaten by the centre of pressure
    # (evaluated on the patch's quadrature, split at the twisting centre: a 1e-3 allowance)
    nodes, w, p = r.nodes_m[0], r.weights_m2[0], r.pressure_Pa[0]
    at_cop = torsion_integral(nodes, w, p, r.centre_of_pressure_m[0])
    assert r.torsion_length_m[0] * force <= at_cop * (1 + 1e-3)


def test_bad_input_is_refused_with_the_reason():
    with pytest.raises(ValueError, match="normal_force_N"):
        felt_patch(-1.0, R)
    with pytest.raises(ValueError, match="part_radius_m"):
        felt_patch(1000.0, 0.0)
    with pytest.raises(ValueError, match="pad 1 would compress the felt"):
        felt_patch([1000.0, 4e5], R)
    with pytest.raises(ValueError, match="felt thickness_m"):
        Felt(thickness_m=0.0)
    with pytest.raises(ValueError, match="pad width_m"):
        Pad(width_m=-0.1)


def test_table_matches_direct_solves():
    forces = np.array([3111.0, 17024.0, 62595.0, 4061.0, 52463.0, 2869.0, 48496.0, 2489.0])
    table = PatchTable.build(np.full(8, R))
    direct = felt_patch(forces, R)
    assert table.torsion_length(forces) == pytest.approx(direct.torsion_length_m, rel=1e-4)
    point = table.at(forces)
    assert point.peak_pressure_Pa == pytest.approx(direct.peak_pressure_Pa, rel=1e-3)
    assert table.max_error(R) < 1e-4
    with pytest.raises(ValueError, match="compresses the felt beyond"):
        table.torsion_length(np.full(8, 1e6))


def test_pad_angles_from_the_pad_frame():
    from twin.contact.patch import pad_angles

    theta = np.array([0.3, 2.0, -1.2])
    alpha = np.array([0.05, -0.02, 0.1])
    beta = np.array([-0.03, 0.08, 0.0])
    normals, centres = [], []
    for th, a, b in zip(theta, alpha, beta):
        e_x = np.array([1.0, 0.0, 0.0])
        e_t = np.array([0.0, -np.sin(th), np.cos(th)])
        e_n = -np.array([0.0, np.cos(th), np.sin(th)])
        # turn the inward normal by alpha about e_x, then by beta about the turned e_theta
        n1 = -np.sin(a) * e_t + np.cos(a) * e_n
        s1 = np.cos(a) * e_t + np.sin(a) * e_n
        n2 = np.cos(b) * n1 + np.sin(b) * np.cross(s1, n1)
        normals.append(n2)
        centres.append(-0.7 * e_n + 0.02 * e_x)
    # the face's slopes: across the pad tan(alpha), along it tan(beta) / cos(alpha)
    got_alpha, got_beta = pad_angles(normals, centres)
    assert got_alpha == pytest.approx(np.tan(alpha), abs=1e-12)
    assert got_beta == pytest.approx(np.tan(beta) / np.cos(alpha), abs=1e-12)
