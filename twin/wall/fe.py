r"""The part's wall by finite elements (pyfe3d Quad4 shells): the independent check of the series.

The same cylinder as :mod:`twin.wall.shell` (radius R, length L, thickness h, E, nu), meshed
with pyfe3d's four-node shell ``Quad4`` (first-order shear deformation, Hughes-Taylor-
Kanoknukulchai bending, Allman-type drilling; see pyfe3d's documentation) on a structured
(x, theta) grid: uniform around the circumference, graded along the axis (fine over the pads'
stations, growing geometrically towards the ends). The nodes lie on the mid-surface; the flat
facets approximate the curvature (the facet error is second order in the element angle).

Boundary conditions, the series' SS3: at both ends the radial and circumferential displacements
vanish (global y and z, the axis being global x = X0); one node holds the axial translation.
Rotations are free.

Loads: a pad's unit force spread by its :class:`~twin.wall.parameters.Footprint`, sampled by
Gauss points (axial uniform, circumferential by the profile), each point force shared by the
four nodes of its element with the bilinear shape functions (consistent nodal forces, as the
series' exact coefficients). Directions: inward normal, e_theta and +X0 at the sample point.

Outputs as the series: radial displacement (outward) at points by bilinear interpolation of the
nodal displacements; stresses from the element's membrane strains and curvatures at the point
(``Quad4Probe.update_BL``), at the inner and outer surfaces, rotated to (x, theta).

Shapes: nodes (X, T) on the grid, X axial and T circumferential; 6 DOF per node. SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import splu

from .parameters import Footprint, Wall


def graded_stations(length_m: float, centres_m, fine_m: float, coarse_m: float,
                    fine_half_width_m: float, growth: float = 1.25, required_m=()) -> np.ndarray:
    """Axial node positions on [0, L]: spacing ``fine_m`` within ``fine_half_width_m`` of each
    centre (positions from 0), growing by ``growth`` per element up to ``coarse_m`` away from
    them; every position of ``required_m`` is a node (its neighbours closer than a third of the
    local spacing are dropped). Sorted, unique, with both ends."""
    xs = np.linspace(0.0, length_m, int(np.ceil(length_m / (0.25 * fine_m))) + 1)
    centres = np.atleast_1d(np.asarray(centres_m, float))
    dist = np.min(np.abs(xs[:, None] - centres[None, :]), axis=1)
    # wanted spacing at each x: fine inside, then geometric growth (spacing ~ fine + (g-1) d)
    want = np.clip(fine_m + (growth - 1.0) * np.maximum(dist - fine_half_width_m, 0.0),
                   fine_m, coarse_m)
    out = [0.0]
    while out[-1] < length_m - 1e-12:
        h = float(np.interp(out[-1], xs, want))
        out.append(min(out[-1] + h, length_m))
    out = np.array(out)
    if len(out) > 2 and out[-1] - out[-2] < 0.3 * (out[-2] - out[-3]):
        out = np.delete(out, -2)
    for x in np.atleast_1d(np.asarray(required_m, float)):
        spacing = float(np.interp(x, xs, want))
        out = np.union1d(out[(np.abs(out - x) >= spacing / 3) | (out == 0) | (out == length_m)],
                         [x])
    return out


def _frame_stiffness(wall: Wall, x, theta, node, flat, N):
    """Ring frames as pyfe3d ``BeamC`` elements around their stations, sharing the shell's nodes
    (on the mid-surface, as the series' frames): in-plane bending I_zz = ``inertia_m4`` with the
    element's y axis radial, area ``area_m2``; out-of-plane bending and torsion nearly free (the
    series neglects them)."""
    from pyfe3d import DOF, INT, BeamC, BeamCData, BeamCProbe
    from pyfe3d.beamprop import BeamProp

    data, probe = BeamCData(), BeamCProbe()
    size = data.KC0_SPARSE_SIZE
    L, T = wall.length_m, len(theta)
    beams = [(int(np.argmin(np.abs(x - (f.axial_m + 0.5 * L)))), f) for f in wall.frames]
    rows = np.zeros(size * T * len(beams), dtype=INT)
    cols = np.zeros_like(rows)
    vals = np.zeros(len(rows))
    k = 0
    for i, frame in beams:
        prop = BeamProp()
        prop.A = frame.area_m2
        prop.E = wall.youngs_modulus_Pa
        prop.G = wall.youngs_modulus_Pa / (2.0 * (1.0 + wall.poisson_ratio))
        prop.Izz = frame.inertia_m4
        prop.Iyy = 1e-9 * frame.inertia_m4
        prop.J = 1e-9 * frame.inertia_m4
        for j in range(T):
            a, b = int(node[i, j]), int(node[i, (j + 1) % T])
            beam = BeamC(probe)
            beam.n1, beam.n2 = a, b
            beam.c1, beam.c2 = DOF * a, DOF * b
            beam.init_k_KC0 = k * size
            mid = 0.5 * (theta[j] + (theta[j] + 2.0 * np.pi / T))
            beam.update_rotation_matrix(0.0, float(np.cos(mid)), float(np.sin(mid)), flat)
            beam.update_probe_xe(flat)
            beam.update_KC0(rows, cols, vals, prop)
            k += 1
    return coo_matrix((vals, (rows, cols)), shape=(N, N)).tocsc()


@dataclass
class ShellMesh:
    """A structured cylinder mesh and its factorised stiffness.

    Attributes:
        wall: The wall.
        x_m: Axial node stations from one end, (X,) [m].
        theta_rad: Node angles, (T,) [rad] (uniform, periodic).
        dofs: Degrees of freedom, 6 X T.
        elements: (E,) pyfe3d Quad4 objects, row-major over (axial, circumferential) cells.
        free: Mask of the free DOF, (dofs,).
        lu: SuperLU factorisation of the free-free stiffness.
        prop: The pyfe3d shell property.
    """

    wall: Wall
    x_m: np.ndarray
    theta_rad: np.ndarray
    dofs: int
    elements: list
    free: np.ndarray
    lu: object
    prop: object
    probe: object
    coords: np.ndarray

    @classmethod
    def build(cls, wall: Wall, axial_centres_m=(0.0,), circumferential_elements: int = 256,
              fine_m: float | None = None, coarse_m: float | None = None,
              fine_half_width_m: float = 0.2) -> ShellMesh:
        """Mesh, assemble and factorise.

        Args:
            wall: The wall.
            axial_centres_m: X0 of the loaded stations (object frame) where the mesh is fine.
            circumferential_elements: T, elements around.
            fine_m: Axial element size near the stations [m]; default the circumferential one.
            coarse_m: Largest axial element [m]; default 8 x fine.
            fine_half_width_m: Half the axial extent of the fine zone around each station [m].
        """
        from pyfe3d import DOF, INT, Quad4, Quad4Data, Quad4Probe
        from pyfe3d.shellprop_utils import isotropic_plate

        R, L = wall.radius_m, wall.length_m
        T = int(circumferential_elements)
        theta = 2.0 * np.pi * np.arange(T) / T
        ds = 2.0 * np.pi * R / T
        fine = ds if fine_m is None else fine_m
        coarse = 8.0 * fine if coarse_m is None else coarse_m
        centres = np.asarray(axial_centres_m, float) + 0.5 * L
        frame_x = np.array([f.axial_m for f in wall.frames]) + 0.5 * L
        x = graded_stations(L, np.concatenate([centres, frame_x]), fine, coarse,
                            fine_half_width_m, required_m=frame_x)
        X = len(x)
        xx, tt = np.meshgrid(x, theta, indexing="ij")
        coords = np.stack([xx, R * np.cos(tt), R * np.sin(tt)], axis=-1).reshape(-1, 3)
        flat = np.ascontiguousarray(coords.ravel())
        node = np.arange(X * T).reshape(X, T)
        # cells (i, j): nodes (i, j) -> (i, j+1) -> (i+1, j+1) -> (i+1, j): theta first, then x
        n1 = node[:-1, :].ravel()
        n2 = np.roll(node, -1, axis=1)[:-1, :].ravel()
        n3 = np.roll(node, -1, axis=1)[1:, :].ravel()
        n4 = node[1:, :].ravel()
        data = Quad4Data()
        probe = Quad4Probe()
        prop = isotropic_plate(thickness=wall.thickness_m, E=wall.youngs_modulus_Pa,
                               nu=wall.poisson_ratio)
        size = data.KC0_SPARSE_SIZE
        E = len(n1)
        rows = np.zeros(size * E, dtype=INT)
        cols = np.zeros(size * E, dtype=INT)
        vals = np.zeros(size * E)
        elements = []
        for e, (a, b, c, d) in enumerate(zip(n1, n2, n3, n4)):
            quad = Quad4(probe)
            quad.n1, quad.n2, quad.n3, quad.n4 = int(a), int(b), int(c), int(d)
            quad.c1, quad.c2, quad.c3, quad.c4 = (DOF * int(a), DOF * int(b), DOF * int(c),
                                                  DOF * int(d))
            quad.init_k_KC0 = e * size
            quad.update_rotation_matrix(flat)
            quad.update_probe_xe(flat)
            quad.update_KC0(rows, cols, vals, prop)
            elements.append(quad)
        N = DOF * X * T
        K = coo_matrix((vals, (rows, cols)), shape=(N, N)).tocsc()
        if wall.frames:
            K = K + _frame_stiffness(wall, x, theta, node, flat, N)
        fixed = np.zeros(N, dtype=bool)
        ends = np.concatenate([node[0], node[-1]])
        fixed[DOF * ends + 1] = True
        fixed[DOF * ends + 2] = True
        fixed[DOF * node[0, 0]] = True
        free = ~fixed
        Kff = K[free][:, free].tocsc()
        # symmetric positive definite: minimum degree on A^T + A, no pivoting (SuperLU with
        # its default partial pivoting is ten times slower here)
        lu = splu(Kff, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                  options={"SymmetricMode": True})
        return cls(wall, x, theta, N, elements, free, lu, prop, probe, coords)

    # --- loads -------------------------------------------------------------------------------

    def _locate(self, x, theta):
        """Cell (i, j) and bilinear coordinates (xi, eta) in [0, 1] of points (x from the end)."""
        T = len(self.theta_rad)
        i = np.clip(np.searchsorted(self.x_m, x, side="right") - 1, 0, len(self.x_m) - 2)
        xi = (x - self.x_m[i]) / (self.x_m[i + 1] - self.x_m[i])
        t = np.mod(theta, 2.0 * np.pi) / (2.0 * np.pi / T)
        j = np.minimum(np.floor(t).astype(int), T - 1)
        eta = t - j
        return i, j, xi, eta

    def _corner_nodes(self, i, j):
        T = len(self.theta_rad)
        jp = (j + 1) % T
        return (i * T + j, i * T + jp, (i + 1) * T + jp, (i + 1) * T + j)

    def load_vectors(self, axial_m, angle_rad, footprint: Footprint, points: int = 24
                     ) -> np.ndarray:
        """Nodal forces of the three unit pad forces (inward normal, e_theta, +X0),
        (dofs, 3) [N]."""
        R, L = self.wall.radius_m, self.wall.length_m
        ga, wa = np.polynomial.legendre.leggauss(points)
        xq = axial_m + 0.5 * L + 0.5 * footprint.length_m * ga
        wxq = 0.5 * wa  # the axial profile is uniform: weights sum to 1
        b = footprint.half_width_m
        sq = footprint.offset_m + b * ga
        A = footprint._amplitude()
        ws = b * wa * A * (1.0 - footprint.curvature * (sq - footprint.offset_m) ** 2)
        X, S = np.meshgrid(xq, sq, indexing="ij")
        W = np.outer(wxq, ws)
        th = angle_rad + S / R
        X, th, W = X.ravel(), th.ravel(), W.ravel()
        e_r = np.stack([np.zeros_like(th), np.cos(th), np.sin(th)], axis=-1)
        e_t = np.stack([np.zeros_like(th), -np.sin(th), np.cos(th)], axis=-1)
        e_x = np.broadcast_to(np.array([1.0, 0.0, 0.0]), e_r.shape)
        i, j, xi, eta = self._locate(X, th)
        corners = self._corner_nodes(i, j)
        shape = ((1 - xi) * (1 - eta), (1 - xi) * eta, xi * eta, xi * (1 - eta))
        out = np.zeros((self.dofs, 3))
        for k, direction in enumerate((-e_r, e_t, e_x)):
            for node, sf in zip(corners, shape):
                for c in range(3):
                    np.add.at(out[:, k], 6 * node + c, W * sf * direction[:, c])
        return out

    def solve(self, loads: np.ndarray) -> np.ndarray:
        """Nodal displacements, (dofs, C), of nodal loads (dofs, C)."""
        u = np.zeros_like(loads)
        u[self.free] = self.lu.solve(np.ascontiguousarray(loads[self.free]))
        return u

    # --- outputs -----------------------------------------------------------------------------

    def radial_displacement(self, u: np.ndarray, axial_m, angle_rad) -> np.ndarray:
        """w (outward) at points (X0, theta), (K, C) [m]."""
        L = self.wall.length_m
        x = np.atleast_1d(axial_m) + 0.5 * L
        th = np.atleast_1d(angle_rad)
        i, j, xi, eta = self._locate(x, th)
        corners = self._corner_nodes(i, j)
        shape = ((1 - xi) * (1 - eta), (1 - xi) * eta, xi * eta, xi * (1 - eta))
        e_r = np.stack([np.zeros_like(th), np.cos(th), np.sin(th)], axis=-1)
        w = 0.0
        for node, sf in zip(corners, shape):
            disp = np.stack([u[6 * node + c] for c in range(3)], axis=1)  # (K, 3, C)
            w = w + sf[:, None] * np.einsum("kc,kcl->kl", e_r, disp)
        return w

    def stresses(self, u: np.ndarray, axial_m, angle_rad) -> np.ndarray:
        """(sigma_x, sigma_theta, tau_x_theta) at the inner and outer surface of points,
        (K, C, 2, 3) [Pa], from the element strains at the point."""
        wall = self.wall
        L, h, nu = wall.length_m, wall.thickness_m, wall.poisson_ratio
        Q = wall.youngs_modulus_Pa / (1 - nu * nu) * np.array(
            [[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, (1 - nu) / 2]])
        x = np.atleast_1d(axial_m) + 0.5 * L
        th = np.atleast_1d(angle_rad)
        i, j, xi, eta = self._locate(x, th)
        T = len(self.theta_rad)
        out = np.zeros((len(x), u.shape[1], 2, 3))
        flat_u = np.ascontiguousarray
        for k in range(len(x)):
            quad = self.elements[i[k] * T + j[k]]
            Rm = np.array([[quad.r11, quad.r12, quad.r13], [quad.r21, quad.r22, quad.r23],
                           [quad.r31, quad.r32, quad.r33]])  # columns: element axes (global)
            ex_g, ey_g, ez_g = Rm[:, 0], Rm[:, 1], Rm[:, 2]
            e_axial = np.array([1.0, 0.0, 0.0])
            e_theta = np.array([0.0, -np.sin(th[k]), np.cos(th[k])])
            e_r = np.array([0.0, np.cos(th[k]), np.sin(th[k])])
            outward = float(ez_g @ e_r)  # +1: element z points out of the part
            # natural coordinates of the point in the element: nodes 1 (i, j), 2 (i, j+1),
            # 3 (i+1, j+1), 4 (i+1, j): theta along xi_e, x along eta_e
            xi_e, eta_e = 2.0 * eta[k] - 1.0, 2.0 * xi[k] - 1.0
            quad.update_probe_xe(flat_u(self.coords.ravel()))
            self.probe.update_BL(xi_e, eta_e, quad.drilling_model)
            p = self.probe
            rows_m = np.array([p.BLexx, p.BLeyy, p.BLgxy])
            rows_k = np.array([p.BLkxx, p.BLkyy, p.BLkxy])
            # element to (x, theta) strain rotation: eps_ab = a.E.b with E in element axes
            a_e = np.array([e_axial @ ex_g, e_axial @ ey_g])
            b_e = np.array([e_theta @ ex_g, e_theta @ ey_g])
            for c in range(u.shape[1]):
                quad.update_probe_ue(flat_u(u[:, c]))
                ue = np.asarray(p.ue)
                em, kk = rows_m @ ue, rows_k @ ue
                for s, z in enumerate((-0.5 * h, 0.5 * h)):
                    zl = z * outward  # element z of the physical surface at z (outward +)
                    e = em + zl * kk
                    E2 = np.array([[e[0], 0.5 * e[2]], [0.5 * e[2], e[1]]])
                    strain = np.array([a_e @ E2 @ a_e, b_e @ E2 @ b_e, 2.0 * a_e @ E2 @ b_e])
                    out[k, c, s] = Q @ strain
        return out
