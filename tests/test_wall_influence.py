"""Influence matrices (twin.wall.influence) and their caches (twin.wall.cache)."""

import numpy as np
import pytest

from twin.wall import VON_MISES_FACTOR, Footprint, Layout, Wall, clear_cache, wall_influence
from twin.wall.cache import cached_wall_influence, load_wall_influence
from twin.wall.shell import ShellSeries

WALL = Wall(radius_m=0.7, length_m=4.0, thickness_m=0.015, youngs_modulus_Pa=72.4e9,
            poisson_ratio=0.33)
LAYOUT = Layout.ring([0.0, 90.0, 180.0, 270.0], axial_m=[0.0, 0.0, 0.3, 0.3])
MODES = (80, 80)


def test_rows_are_the_series_evaluated_directly():
    inf = wall_influence(LAYOUT, WALL, modes=MODES, cache=False)
    series = ShellSeries.build(WALL, *MODES)
    forces = np.array([[10e3, 2e3, -1e3], [5e3, 0.0, 3e3], [20e3, -4e3, 0.0], [1e3, 1e3, 1e3]])
    total = 0.0
    for j in range(4):
        amp = series.amplitudes(
            series.load_coefficients(LAYOUT.axial_m[j], LAYOUT.angles_rad[j], Footprint()))
        total = total + np.tensordot(forces[j], amp, axes=1)
    direct_w = series.displacements(total, LAYOUT.axial_m, LAYOUT.angles_rad)[:, 2]
    direct_s = series.stresses(total, LAYOUT.axial_m, LAYOUT.angles_rad)
    assert inf.radial_displacement(forces) == pytest.approx(direct_w, rel=1e-10)
    assert inf.stress(forces) == pytest.approx(direct_s, rel=1e-9, abs=1e-6)
    around = series.ring_of_points(total, 0.3, inf.ring_angles_rad)
    assert inf.ring(forces)[1] == pytest.approx(around, rel=1e-9, abs=1e-15)
    # distortion: the radial displacement less the station's n = 1 harmonic
    ring0 = inf.ring(forces)[0]
    th = inf.ring_angles_rad
    c1 = 2 * np.mean(ring0 * np.cos(th))
    s1 = 2 * np.mean(ring0 * np.sin(th))
    for i in (0, 1):
        expected = direct_w[i] - c1 * np.cos(LAYOUT.angles_rad[i]) - s1 * np.sin(
            LAYOUT.angles_rad[i])
        assert inf.distortion(forces)[i] == pytest.approx(expected, rel=1e-9)


def test_von_mises_factor():
    assert VON_MISES_FACTOR.T @ VON_MISES_FACTOR == pytest.approx(
        np.array([[1.0, -0.5, 0.0], [-0.5, 1.0, 0.0], [0.0, 0.0, 3.0]]), rel=1e-12)
    inf = wall_influence(LAYOUT, WALL, modes=MODES)
    forces = np.array([[10e3, 2e3, -1e3], [5e3, 0.0, 3e3], [20e3, -4e3, 0.0], [1e3, 1e3, 1e3]])
    sx, st, t = np.moveaxis(inf.stress(forces), -1, 0)
    assert inf.von_mises(forces) == pytest.approx(np.sqrt(sx**2 - sx * st + st**2 + 3 * t**2))


def test_memory_cache_per_layout_and_wall():
    clear_cache()
    first = wall_influence(LAYOUT, WALL, modes=MODES)
    assert wall_influence(LAYOUT, WALL, modes=MODES) is first
    other_wall = Wall(0.7, 4.0, 0.012, 72.4e9, 0.33)
    assert wall_influence(LAYOUT, other_wall, modes=MODES) is not first
    moved = Layout.ring([0.0, 90.0, 180.0, 271.0], axial_m=[0.0, 0.0, 0.3, 0.3])
    assert wall_influence(moved, WALL, modes=MODES) is not first
    assert wall_influence(LAYOUT, WALL, Footprint.uniform(0.1, 0.1), modes=MODES) is not first


def test_disk_cache_round_trip(tmp_path):
    clear_cache()
    assert load_wall_influence(LAYOUT, WALL, directory=tmp_path, modes=MODES) is None
    made = cached_wall_influence(LAYOUT, WALL, directory=tmp_path, modes=MODES)
    assert len(list(tmp_path.glob("*.npz"))) == 1
    clear_cache()
    loaded = cached_wall_influence(LAYOUT, WALL, directory=tmp_path, modes=MODES)
    assert loaded is not made
    for name in ("radial_m_per_N", "distortion_m_per_N", "stress_Pa_per_N",
                 "ring_radial_m_per_N"):
        assert np.array_equal(getattr(loaded, name), getattr(made, name))
    # another resolution is another entry
    assert load_wall_influence(LAYOUT, WALL, directory=tmp_path, modes=(81, 80)) is None


def test_a_frame_stiffens_its_ring():
    from twin.wall import Frame

    framed = Wall(0.7, 4.0, 0.015, 72.4e9, 0.33, frames=(Frame(0.0, 2e-3, 2e-6),))
    bare = wall_influence(LAYOUT, WALL, modes=MODES)
    stiff = wall_influence(LAYOUT, framed, modes=MODES)
    # a frame under the first ring of pads: the distortion there shrinks, the other ring's less
    d_bare = np.abs(np.diagonal(bare.distortion_m_per_N[:, :, 0]))
    d_stiff = np.abs(np.diagonal(stiff.distortion_m_per_N[:, :, 0]))
    assert np.all(d_stiff[:2] < 0.8 * d_bare[:2])
    assert np.all(d_stiff < d_bare)
    assert np.all(d_stiff[2:] > d_stiff[:2].max())
    with pytest.raises(ValueError, match="outside the part"):
        Wall(0.7, 4.0, 0.015, 72.4e9, 0.33, frames=(Frame(2.5, 1e-3, 1e-6),))


@pytest.mark.parametrize("force, adapt", [(9009.0, 0.0), (90000.0, 0.0), (9009.0, 0.02)])
def test_footprint_of_a_patch_is_its_pressure(force, adapt):
    # the strip's pressure k (d + alpha s - s^2 / 2R) is F X(u) S(s) of the footprint
    from twin.contact.patch import felt_patch

    r = felt_patch(force, 0.7, adapt_rad=adapt)
    fp = Footprint.from_patch(r, 0, 0.125, 0.7, adapt_rad=adapt)
    s = r.nodes_m[0, :, 1]
    inside = r.weights_m2[0] > 0
    A = fp._amplitude()
    profile = A * (1 - fp.curvature * (s - fp.offset_m) ** 2) * (np.abs(s - fp.offset_m)
                                                                 <= fp.half_width_m)
    assert force * profile[inside] / fp.length_m == pytest.approx(r.pressure_Pa[0][inside],
                                                                  rel=1e-9)


def test_object_frame_forces():
    from twin.wall import to_wall_basis, wall_basis

    angles = np.radians([0.0, 90.0, 180.0, 270.0])
    B = wall_basis(angles)
    assert np.einsum("nij,nkj->nik", B, B) == pytest.approx(np.broadcast_to(np.eye(3), B.shape))
    # a clamp at 90 deg (+Z0) pushing inward pushes along -Z0
    assert to_wall_basis([[0.0, 0.0, -5.0]] * 4, angles)[1] == pytest.approx([5.0, 0.0, 0.0])
    inf = wall_influence(LAYOUT, WALL, modes=MODES)
    f_obj = np.array([[1e3, -2e3, 3e3], [0.0, 1e3, -4e3], [2e3, 2e3, 0.0], [-1e3, 0.0, 1e3]])
    assert inf.object_frame_rows() @ f_obj.ravel() == pytest.approx(
        inf.radial_displacement(to_wall_basis(f_obj, LAYOUT.angles_rad)), rel=1e-12)
