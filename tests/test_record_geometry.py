"""Meshes, drawing scales, colours and entity names of the recorder."""

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from twin.record import colors, geometry, paths


def signed_volume(mesh):
    """Divergence theorem: equals the enclosed volume iff the mesh is closed and wound outward."""
    v, t = mesh
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    return np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0


def polygon_area(r, n):
    return 0.5 * n * r * r * math.sin(2 * math.pi / n)


@given(st.floats(0.05, 3.0), st.floats(0.05, 10.0), st.integers(8, 96))
def test_the_part_cylinder_is_closed_and_outward(radius, length, n):
    """Signed volume = n-gon area x length, and the cylinder spans x = -L/2..L/2 about X0."""
    mesh = geometry.cylinder_x(radius, length, n)
    assert math.isclose(signed_volume(mesh), polygon_area(radius, n) * length, rel_tol=1e-9)
    np.testing.assert_allclose(
        [mesh[0][:, 0].min(), mesh[0][:, 0].max()], [-length / 2, length / 2]
    )


@given(st.floats(0.1, 2.0), st.floats(0.01, 0.5), st.floats(0.01, 0.2), st.floats(-1, 1))
def test_the_ring_is_closed_and_outward(inner, thickness, width, axial):
    """Signed volume = (outer n-gon - inner n-gon) x width, centred at x = axial."""
    n = 96
    mesh = geometry.ring_x(inner, inner + thickness, width, axial, n)
    expected = (polygon_area(inner + thickness, n) - polygon_area(inner, n)) * width
    assert math.isclose(signed_volume(mesh), expected, rel_tol=1e-9)
    x = mesh[0][:, 0]
    assert math.isclose((x.min() + x.max()) / 2, axial, abs_tol=1e-12)
    assert math.isclose(x.max() - x.min(), width, rel_tol=1e-9)


@given(st.floats(0.05, 2.0), st.floats(0.01, 1.0))
def test_the_friction_cone_has_half_angle_atan_mu(mu, height):
    """Cone volume = n-gon(mu h) x h / 3; every rim point at angle atan(mu) from +z."""
    n = 32
    mesh = geometry.cone_z(mu, height, n)
    assert math.isclose(
        signed_volume(mesh), polygon_area(mu * height, n) * height / 3, rel_tol=1e-9
    )
    rim = mesh[0][1:-1]
    np.testing.assert_allclose(np.arctan2(np.hypot(rim[:, 0], rim[:, 1]), rim[:, 2]), math.atan(mu))


@given(st.floats(1e-6, 1e9))
def test_nice_numbers_bracket_the_value_within_a_factor_2_5(value):
    """nice_floor(v) <= v <= nice_ceil(v), each 1, 2 or 5 times a power of ten, ratio <= 2.5."""
    for nice in (geometry.nice_ceil(value), geometry.nice_floor(value)):
        mantissa = nice / 10 ** math.floor(math.log10(nice) + 1e-12)
        assert min(abs(mantissa - m) for m in (1, 2, 5)) < 1e-9
    assert geometry.nice_floor(value) <= value * (1 + 1e-12)
    assert geometry.nice_ceil(value) >= value * (1 - 1e-12)
    assert geometry.nice_ceil(value) <= 2.5 * value * (1 + 1e-12)


@given(st.floats(1.0, 1e7), st.floats(0.01, 2.0))
def test_the_largest_arrow_fits_the_target_length(largest, target):
    """|f|max / newtons_per_metre <= target, and the legend force is at most the largest force."""
    per_metre, legend = geometry.force_scale(largest, target)
    assert largest / per_metre <= target * (1 + 1e-9)
    assert largest / per_metre > target / 2.5 - 1e-12
    assert legend <= largest * (1 + 1e-12)


@given(st.lists(st.text(min_size=0, max_size=8), min_size=1, max_size=12))
def test_entity_names_are_unique_single_path_parts(names):
    """Any clamp names give unique parts of only [A-Za-z0-9_-], one per clamp, in order."""
    out = paths.entity_names(names)
    assert len(out) == len(names) == len(set(out))
    assert all(
        part and all(c.isascii() and (c.isalnum() or c in "_-") for c in part) for part in out
    )
    assert paths.entity_names(["clamp_1", "clamp_2"]) == ["clamp_1", "clamp_2"]


@given(st.lists(st.floats(0.0, 1.0), min_size=2, max_size=30))
def test_cone_use_colours_run_from_green_to_orange(uses):
    """0 is green, 1 (on the cone) orange; more cone use never makes a colour less red than
    green (red minus green never falls); no cone use is ever the over-supply red."""
    uses = np.sort(np.asarray(uses))
    rgb = colors.cone_use_rgb(uses).astype(int)
    assert np.all(np.diff(rgb[:, 0] - rgb[:, 1]) >= -1)  # rounding
    np.testing.assert_array_equal(colors.cone_use_rgb([0.0, 1.0, 2.0, np.inf]),
                                  [(40, 175, 80), (250, 120, 20), (250, 120, 20), (250, 120, 20)])
    assert not np.any(np.all(rgb == colors.OVER_SUPPLY_RGB, axis=1))


def _distance(a, b) -> float:
    return float(np.linalg.norm(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))


def test_each_colour_has_one_meaning():
    """The meaning colours stay apart (at least 60 RGB units between any two of them, and
    between each and every colour of the cone-use and pressure ramps they are not part of):
    red is only over the supply, magenta only a slipping pad, and so on."""
    ramp = np.linspace(0.0, 1.0, 101)
    cone = colors.cone_use_rgb(ramp)
    pressure = colors.pressure_rgb(ramp * 1e5, 1e5)
    singles = {"over supply": colors.OVER_SUPPLY_RGB, "slip": colors.SLIP_RGB,
               "optimizer": colors.OPTIMIZER_RGB, "load": colors.LOAD_RGB,
               "displaced": colors.DISPLACED_RGB, "lost": colors.LOST_RGB}
    names = list(singles)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            assert _distance(singles[a], singles[b]) > 60, (a, b)
        for ramp_name, rows in (("cone use", cone), ("pressure", pressure)):
            assert min(_distance(singles[a], c) for c in rows) > 60, (a, ramp_name)
    assert min(_distance(c, p) for c in cone for p in pressure) > 60
    assert len(colors.MEANINGS) == len({colour for colour, _ in colors.MEANINGS})


@given(st.lists(st.floats(0.0, 3e6), min_size=1, max_size=30), st.floats(1e5, 1e6))
def test_arms_over_the_supply_are_red_and_only_they(pressures, supply):
    """pressure_rgb is the over-supply red exactly where p > supply (beyond SUPPLY_RTOL)."""
    p = np.asarray(pressures)
    red = np.all(colors.pressure_rgb(p, supply) == colors.OVER_SUPPLY_RGB, axis=1)
    np.testing.assert_array_equal(red, p > supply * (1 + colors.SUPPLY_RTOL))


def test_the_cutaway_part_and_its_outline_span_the_part():
    """cylinder_x from a start point, and the outline's circles and generators, in x and radius."""
    v, _ = geometry.cylinder_x(0.7, 1.5, 32, start_m=-2.0)
    np.testing.assert_allclose([v[:, 0].min(), v[:, 0].max()], [-2.0, -0.5])
    strips = geometry.outline_x(0.7, -0.1, 2.0, lines=12)
    assert len(strips) == 2 + 12
    points = np.vstack(strips)
    np.testing.assert_allclose(np.hypot(points[:, 1], points[:, 2]), 0.7)
    np.testing.assert_allclose([points[:, 0].min(), points[:, 0].max()], [-0.1, 2.0])
