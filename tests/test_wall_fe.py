"""The finite-element shell (pyfe3d) against the shell series on the paper's 15 t part.

The part: R = 0.7 m, L = 4 m (paper-15t), an aluminium wall (2219-T87: E = 72.4 GPa, nu = 0.33,
MMPDS) 15 mm thick: R/h = 47, a thin shell for both theories (Kirchhoff-Love series,
first-order shear FE), and the thinnest of 10, 12, 15 and 20 mm on which the paper's optimum
keeps the peak von Mises stress (184 MPa, outer skin under clamp 3) below two thirds of the
alloy's 393 MPa yield (docs/contact.md). Eight clamps at the paper's angles, pads 160 x 125 mm
spreading their force uniformly.
"""

import numpy as np
import pytest

pytest.importorskip("pyfe3d")
pytestmark = pytest.mark.slow  # the FE factorisation: about 10 s

from twin.wall.influence import wall_influence
from twin.wall.parameters import Layout, Wall

ANGLES_DEG = [36.869897645844021, 216.86989764584402, 72.474431626277138, 252.47443162627714,
              107.52556837372286, 287.52556837372286, 143.13010235415598, 323.13010235415598]
WALL = Wall(radius_m=0.7, length_m=4.0, thickness_m=0.015, youngs_modulus_Pa=72.4e9,
            poisson_ratio=0.33)
# the paper-15t optimum (twin.solve), per clamp in the wall basis (inward, e_theta, +X0) [kN]
PAPER_FORCES_N = 1e3 * np.array([
    [3.111, -0.634, 0.866], [17.024, 1.556, 6.518], [62.595, -24.368, 4.230],
    [4.061, 0.143, 1.522], [52.463, 11.383, -17.082], [2.869, -0.028, 1.054],
    [48.496, 14.944, 12.007], [2.489, -0.139, 0.885]])


@pytest.fixture(scope="module")
def both():
    layout = Layout.ring(ANGLES_DEG)
    series = wall_influence(layout, WALL)
    fe = wall_influence(layout, WALL, method="fe", fe_elements=160)
    return series, fe


def test_influence_matrices_agree(both):
    series, fe = both
    for field in ("radial_m_per_N", "distortion_m_per_N"):
        a, b = getattr(series, field), getattr(fe, field)
        for k in range(3):  # normal, circumferential, axial unit forces
            scale = np.max(np.abs(a[:, :, 0]))
            assert np.max(np.abs(a[:, :, k] - b[:, :, k])) < 0.05 * scale, (field, k)
        # the normal columns one by one, against their own largest entry
        assert np.all(np.max(np.abs(a[:, :, 0] - b[:, :, 0]), axis=0)
                      < 0.05 * np.max(np.abs(a[:, :, 0]), axis=0))
    # a pad's own stress under its own normal force, both surfaces, every component
    for i in range(8):
        s_series = series.stress_Pa_per_N[i, :, :, i, 0]
        s_fe = fe.stress_Pa_per_N[i, :, :, i, 0]
        assert np.max(np.abs(s_series - s_fe)) < 0.05 * np.max(np.abs(s_series))


def test_paper_load_agrees(both):
    series, fe = both
    w_s, w_f = series.radial_displacement(PAPER_FORCES_N), fe.radial_displacement(PAPER_FORCES_N)
    assert np.max(np.abs(w_s - w_f)) < 0.05 * np.max(np.abs(w_s))
    d_s, d_f = series.distortion(PAPER_FORCES_N), fe.distortion(PAPER_FORCES_N)
    assert np.max(np.abs(d_s - d_f)) < 0.05 * np.max(np.abs(d_s))
    vm_s, vm_f = series.von_mises(PAPER_FORCES_N), fe.von_mises(PAPER_FORCES_N)
    assert np.max(np.abs(vm_s - vm_f)) < 0.05 * np.max(vm_s)
    ring_s, ring_f = series.ring(PAPER_FORCES_N), fe.ring(PAPER_FORCES_N)
    assert np.max(np.abs(ring_s - ring_f)) < 0.05 * np.max(np.abs(ring_s))
    # the wall's choice: the peak von Mises stays below 2/3 of 2219-T87's 393 MPa yield
    assert max(vm_s.max(), vm_f.max()) < 2 / 3 * 393e6


def test_frames_agree():
    # a 20 x 60 mm aluminium frame (60 mm radial) under the clamp ring: FE beams (pyfe3d BeamC
    # on the shell's nodes) against the series' frame coupling. Deflections only: on the frame's
    # line the stress of both models is that of a line reaction, resolved by neither
    from twin.wall.parameters import Frame

    layout = Layout.ring(ANGLES_DEG)
    framed = Wall(radius_m=0.7, length_m=4.0, thickness_m=0.015, youngs_modulus_Pa=72.4e9,
                  poisson_ratio=0.33, frames=(Frame(0.0, 1.2e-3, 0.02 * 0.06**3 / 12),))
    series = wall_influence(layout, framed)
    fe = wall_influence(layout, framed, method="fe", fe_elements=128)
    bare = wall_influence(layout, WALL)
    for field in ("radial_m_per_N", "distortion_m_per_N"):
        a, b = getattr(series, field)[:, :, 0], getattr(fe, field)[:, :, 0]
        assert np.max(np.abs(a - b)) < 0.05 * np.max(np.abs(a)), field
    d_framed = np.abs(series.distortion(PAPER_FORCES_N))
    assert np.max(np.abs(d_framed - np.abs(fe.distortion(PAPER_FORCES_N)))) < 0.05 * d_framed.max()
    # the frame takes a third of the paper load's peak distortion away
    assert d_framed.max() < 0.75 * np.abs(bare.distortion(PAPER_FORCES_N)).max()
