"""Print every number of docs/contact.md from runs: ``python -m twin.wall.checks [--fe]``.

Each line names the check, the model's value and the closed form or second method it is held
against (the tests in tests/test_contact_patch.py and tests/test_wall_*.py assert the same).
``--fe`` adds the finite-element comparison on the 15 t part (about 10 s).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..contact.felt import Felt
from ..contact.patch import Pad, felt_patch, max_normal_force_N
from .influence import wall_influence
from .parameters import Footprint, Layout, Wall
from .ring import Ring, equal_loads_deflection, ring_response
from .shell import ShellSeries

PAPER_ANGLES_DEG = (36.869897645844021, 216.86989764584402, 72.474431626277138,
                    252.47443162627714, 107.52556837372286, 287.52556837372286,
                    143.13010235415598, 323.13010235415598)
# the paper-15t optimum (twin.solve), per clamp in the wall basis (inward, e_theta, +X0) [N]
PAPER_FORCES_N = 1e3 * np.array([
    [3.111, -0.634, 0.866], [17.024, 1.556, 6.518], [62.595, -24.368, 4.230],
    [4.061, 0.143, 1.522], [52.463, 11.383, -17.082], [2.869, -0.028, 1.054],
    [48.496, 14.944, 12.007], [2.489, -0.139, 0.885]])
ALUMINIUM = {"youngs_modulus_Pa": 72.4e9, "poisson_ratio": 0.33}  # 2219-T87, MMPDS
YIELD_PA = 393e6  # 2219-T87 tensile yield, MMPDS (A-basis, plate)


def patch_lines() -> list[str]:
    out = []
    k = Felt().foundation_modulus_Pa_per_m
    r = felt_patch([9009.0, 62595.0], 0.7)
    for i, f in enumerate((9009.0, 62595.0)):
        a = (3 * 0.7 * f / (2 * 0.160 * k)) ** (1 / 3)
        out.append(
            f"patch {f / 1e3:.3f} kN, flat 160 x 125 mm pad, E 10 MPa over 5 mm, R 0.7 m: width "
            f"{1e3 * r.width_m[i]:.2f} mm (closed form 2a = {2e3 * a:.2f} mm), peak "
            f"{r.peak_pressure_Pa[i] / 1e6:.3f} MPa (k a^2 / 2R = {k * a * a / 1.4 / 1e6:.3f}), "
            f"compression {1e3 * r.max_compression_m[i]:.3f} mm, mean pressure "
            f"{r.mean_pressure_Pa[i] / 1e6:.3f} MPa, e {1e3 * r.torsion_length_m[i]:.2f} mm, "
            f"torsional stiffness {r.torsional_stiffness_Nm_per_rad[i]:.0f} N m/rad"
        )
    f_strip = 2 * 0.160 * k * 0.0625**3 / (3 * 0.7)
    out.append(f"patch: the strip reaches the pad's sides (a = W/2) at {f_strip / 1e3:.2f} kN")
    for p in (1.4e6, 5.0e6):
        out.append(f"patch: largest f_n at a {p / 1e6:g} MPa peak (flat pad): "
                   f"{max_normal_force_N(p, 0.7)[0] / 1e3:.2f} kN")
    conf = felt_patch(20000.0, 0.7, Pad(radius_m=0.7))
    A, B = 0.080, 0.0625
    d = math.hypot(A, B)
    e = (2 * A * B * d + A**3 * math.log((B + d) / A) + B**3 * math.log((A + d) / B)) / (6 * A * B)
    out.append(f"patch: conforming pad, uniform rectangle: e {1e3 * conf.torsion_length_m[0]:.4f} "
               f"mm (closed form {1e3 * e:.4f} mm)")
    for alpha in (0.01, 0.04):
        t = felt_patch(9009.0, 0.7, adapt_rad=alpha)
        out.append(f"patch: adapt {alpha} rad moves the centre of pressure "
                   f"{1e3 * t.centre_of_pressure_m[0, 1]:.3f} mm (alpha R = {700 * alpha:.3f} mm)")
    return out


def patch_table() -> list[str]:
    """The patch against the normal force (flat default pad on R = 0.7 m, linear felt)."""
    forces = np.array([1e3, 3e3, 9.009e3, 30e3, 62.595e3, 90e3])
    r = felt_patch(forces, 0.7)
    rows = [("| f_n [kN] | width [mm] | area [cm^2] | peak [MPa] | f_n / pad area [MPa] | "
            "centre / (f_n / pad area) | e [mm] | compression [mm] |"),
            "|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for i, f in enumerate(forces):
        nominal = f / (0.160 * 0.125)
        rows.append(
            f"| {f / 1e3:.3f} | {1e3 * r.width_m[i]:.1f} | {1e4 * r.area_m2[i]:.1f} | "
            f"{r.peak_pressure_Pa[i] / 1e6:.3f} | {nominal / 1e6:.3f} | "
            f"{Felt().pressure(r.centre_compression_m[i]) / nominal:.2f} | "
            f"{1e3 * r.torsion_length_m[i]:.1f} | {1e3 * r.max_compression_m[i]:.3f} |"
        )
    return rows


def ring_lines() -> list[str]:
    ring = Ring(0.7, 2.0e4, 1.0e18)
    unit = 0.7**3 / 2.0e4
    r = ring_response(ring, [0.0, np.pi], [1.0, 1.0], [0.0, 0.0], [0.0, np.pi / 2, np.pi])
    eight = ring_response(ring, np.pi / 4 * np.arange(8), np.ones(8), np.zeros(8), [0.0])
    pinched = -(r.radial_m[0] + r.radial_m[2]) / unit
    return [
        (f"ring: pinched diameter change {pinched:.6f} P R^3/EI "
         f"(pi/4 - 2/pi = {np.pi / 4 - 2 / np.pi:.6f}; the issue's 0.14868)"),
        (f"ring: 8 loads, deflection under each {-eight.radial_m[0] / unit:.4e} P R^3/EI "
         f"(Castigliano {equal_loads_deflection(8):.4e}; the issue's 6.92e-4); pinched / 8 = "
         f"{r.radial_m[0] / eight.radial_m[0]:.1f}"),
    ]


def _line_loads(series, angles):
    L = series.wall.length_m
    fp = Footprint(length_m=L, half_width_m=1e-5)
    return sum(series.amplitudes(series.load_coefficients(0.0, a, fp))[0] * L for a in angles)


def shell_lines() -> list[str]:
    out = []
    for L, angles, name, modes in ((4.0, np.pi / 4 * np.arange(8), "8 line loads", 200),
                                   (80.0, np.array([0.0, np.pi]), "pinched", 400)):
        wall = Wall(1.0, L, 0.02, 70e9, 0.3)
        series = ShellSeries.build(wall, modes, 64)
        w = series.displacements(_line_loads(series, angles), [0.0], [0.0])[0, 2]
        ring = Ring(1.0, wall.bending_rigidity_Nm, wall.membrane_rigidity_N_per_m)
        w_ring = ring_response(ring, angles, np.ones(len(angles)), np.zeros(len(angles)),
                               [0.0]).radial_m[0]
        out.append(f"shell series vs ring, {name}, R 1 m, h 20 mm, L {L:g} m: under a load "
                   f"{w:.4e} m vs {w_ring:.4e} m ({100 * (w / w_ring - 1):+.2f} %)")
    return out


def frame_lines() -> list[str]:
    """Frames every 0.1 m with E I_f / spacing = D, E A_f / spacing = C / 2: a smeared ring."""
    from .parameters import Frame

    E, nu, h, spacing = 70e9, 0.3, 0.02, 0.1
    D = E * h**3 / (12 * (1 - nu * nu))
    C = E * h / (1 - nu * nu)
    frames = tuple(Frame(float(x), 0.5 * C * spacing / E, D * spacing / E)
                   for x in np.arange(-1.8, 1.8 + 1e-9, spacing))
    series = ShellSeries.build(Wall(1.0, 4.0, h, E, nu, frames=frames), 200, 64)
    angles = np.pi / 4 * np.arange(8)
    w = series.displacements(_line_loads(series, angles), [0.0, 0.05], [0.0, 0.0])[:, 2]
    smeared = ring_response(Ring(1.0, 2 * D, 1.5 * C), angles, np.ones(8), np.zeros(8),
                            [0.0]).radial_m[0]
    return [(f"frames every 0.1 m (37) on the short tube, 8 line loads: at a frame "
            f"{100 * (w[0] / smeared - 1):+.2f} %, midway {100 * (w[1] / smeared - 1):+.2f} % "
            f"against the smeared ring (EI = 2 D, EA = 1.5 C)")]


def wall_lines(fe: bool) -> list[str]:
    out = []
    layout = Layout.ring(PAPER_ANGLES_DEG)
    for h in (0.010, 0.012, 0.015, 0.020):
        wall = Wall(0.7, 4.0, h, **ALUMINIUM)
        inf = wall_influence(layout, wall)
        vm = inf.von_mises(PAPER_FORCES_N)
        out.append(
            f"15 t part, aluminium wall h {1e3 * h:g} mm: peak |w| "
            f"{1e3 * np.max(np.abs(inf.radial_displacement(PAPER_FORCES_N))):.2f} mm, peak "
            f"distortion {1e3 * np.max(np.abs(inf.distortion(PAPER_FORCES_N))):.2f} mm, peak von "
            f"Mises {vm.max() / 1e6:.0f} MPa (pad {int(np.argmax(vm.max(axis=1))) + 1}); 2/3 "
            f"of yield {2 / 3 * YIELD_PA / 1e6:.0f} MPa"
        )
    wall = Wall(0.7, 4.0, 0.015, **ALUMINIUM)
    series = wall_influence(layout, wall)
    strip = tuple(
        Footprint.from_patch(felt_patch(f, 0.7), 0, 0.125, 0.7) for f in PAPER_FORCES_N[:, 0]
    )
    narrow = wall_influence(layout, wall, strip)
    for name, inf in (("uniform pad", series), ("Winkler strips", narrow)):
        out.append(f"15 t, h 15 mm, footprint {name}: w under clamp 3 "
                   f"{1e3 * inf.radial_displacement(PAPER_FORCES_N)[2]:.3f} mm, von Mises "
                   f"{inf.von_mises(PAPER_FORCES_N)[2].max() / 1e6:.1f} MPa")
    if fe:
        other = wall_influence(layout, wall, method="fe", fe_elements=160)
        for label, a, b in (
            ("w", series.radial_displacement(PAPER_FORCES_N),
             other.radial_displacement(PAPER_FORCES_N)),
            ("distortion", series.distortion(PAPER_FORCES_N), other.distortion(PAPER_FORCES_N)),
            ("von Mises", series.von_mises(PAPER_FORCES_N).max(axis=1),
             other.von_mises(PAPER_FORCES_N).max(axis=1)),
        ):
            out.append(f"15 t, h 15 mm, FE (160 around) vs series, {label}: largest difference "
                       f"{100 * np.max(np.abs(a - b)) / np.max(np.abs(a)):.2f} % of the largest")
        from .parameters import Frame

        framed = Wall(0.7, 4.0, 0.015, frames=(Frame(0.0, 1.2e-3, 0.02 * 0.06**3 / 12),),
                      **ALUMINIUM)
        fs = wall_influence(layout, framed)
        ff = wall_influence(layout, framed, method="fe", fe_elements=128)
        d_bare = np.max(np.abs(series.distortion(PAPER_FORCES_N)))
        F = PAPER_FORCES_N
        d_s = fs.distortion(F)
        w_gap = _gap(fs.radial_displacement(F), ff.radial_displacement(F))
        d_gap = _gap(d_s, ff.distortion(F))
        vm_s, vm_f = fs.von_mises(F).max(axis=1), ff.von_mises(F).max(axis=1)
        out.append(
            f"15 t, h 15 mm, a 20 x 60 mm frame under the clamps: peak distortion "
            f"{1e3 * np.max(np.abs(d_s)):.2f} mm (bare {1e3 * d_bare:.2f} mm); FE (128 around) "
            f"vs series: w {100 * w_gap:.2f} %, distortion {100 * d_gap:.2f} %, von Mises on the "
            f"frame line {100 * _gap(vm_s, vm_f):.1f} % of the largest (peak "
            f"{vm_s.max() / 1e6:.0f} MPa series, {vm_f.max() / 1e6:.0f} MPa FE)"
        )
    return out


def _gap(a, b) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(a)))


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fe", action="store_true", help="add the FE comparison (~10 s)")
    args = parser.parse_args(argv)
    for line in (patch_lines() + patch_table() + ring_lines() + shell_lines() + frame_lines()
                 + wall_lines(args.fe)):
        print(line)


if __name__ == "__main__":
    main()
