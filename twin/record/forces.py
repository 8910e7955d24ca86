r"""Force arrows to a stated scale, coloured by cone use; the legend; the load on the part.

A force f_i [N] is drawn from its contact point r_i along f_i, |f_i| / ``newtons_per_metre``
long [m] (:func:`~twin.record.geometry.force_scale`: a round number, the largest force at most
0.5 R long), so it points into the part and lies inside its friction cone exactly when f_i
does. Its colour is :func:`~twin.record.colors.cone_use_rgb` of its cone use
:math:`\|f_t\| / (\mu f_z)` (green: purely normal, orange: on the cone). Arrows are float32 in
Rerun; each force entity also carries the exact float64 ``force_N`` (3,), ``normal_force_N``
and ``cone_use``. The legend (``world/legend``) is an arrow of a round force with its value
and the exact ``newtons_per_metre``, in the world (it stays put when the fixture rolls). The
load L = -w acts at the centre of mass: a fixed-length arrow (0.6 R, not to scale) labelled
with |F| and |M|, exact ``load_wrench_N``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import rerun as rr

from ..contact import cone_use as cone_use_of
from ..units import force_scale as unit_scale
from . import colors, geometry, moving, paths
from .scene import part_size

START_RGB = list(colors.OPTIMIZER_RGB)
ITERATE_RGB = list(colors.OPTIMIZER_RGB)
LOAD_RGB = list(colors.LOAD_RGB)
LEGEND_RGB = list(colors.NEUTRAL_RGB)
ARROW_LENGTH_OF_R = 0.5
"""The largest force is drawn at most this fraction of the part radius long."""


@dataclass(frozen=True)
class Scale:
    """How forces are drawn: length = |f| / newtons_per_metre [m]; legend arrow of legend_force_N.

    ``arrow_radius_m`` is the drawn thickness of an arrow (2 % of the part radius).
    """

    newtons_per_metre: float
    legend_force_N: float
    arrow_radius_m: float

    @classmethod
    def for_forces(cls, forces_N: np.ndarray, radius_m: float) -> Scale:
        """The scale for forces (..., 3) [N] on a part of radius ``radius_m`` [m]."""
        largest = float(np.max(np.linalg.norm(np.asarray(forces_N), axis=-1), initial=0.0))
        return cls(*geometry.force_scale(largest, ARROW_LENGTH_OF_R * radius_m), 0.02 * radius_m)


def force_cone_use(problem, forces_N: np.ndarray) -> np.ndarray:
    """Cone use of object-frame forces (N, 3) [N] in the problem's contact frames, (N,)."""
    R = problem.frames.rotations()  # columns t1, t2, z
    local = np.einsum("nji,nj->ni", R, np.asarray(forces_N, dtype=float))
    return cone_use_of(local[:, [2, 0, 1]], problem.mu)


def log_forces(
    rec: rr.RecordingStream,
    problem,
    names: list[str],
    forces_N: np.ndarray,
    scale: Scale,
    entity: str = "force",
    color=None,
    cone_use=None,
) -> None:
    """Static arrows f_i / scale at r_i, exact values beside.

    Coloured by ``cone_use`` (N,) (default: that of the forces, :func:`force_cone_use`), or
    all in ``color``.
    """
    f = problem.frames
    forces_N = np.asarray(forces_N, dtype=float)
    use = force_cone_use(problem, forces_N) if cone_use is None else np.asarray(cone_use)
    rgb = colors.cone_use_rgb(use) if color is None else np.tile(color, (len(names), 1))
    for i, name in enumerate(names):
        rec.log(
            f"{paths.clamp(name)}/{entity}",
            rr.Arrows3D(
                origins=[f.positions[i]],
                vectors=[forces_N[i] / scale.newtons_per_metre],
                colors=[rgb[i]],
                radii=scale.arrow_radius_m,
            ),
            rr.AnyValues(
                force_N=forces_N[i],
                normal_force_N=float(forces_N[i] @ f.normals[i]),
                cone_use=float(use[i]),
            ),
            static=True,
            strict=True,
        )


def log_force_sequence(rec, index, problem, names, forces_rows, cone_use_rows, scale: Scale):
    """Arrows over K ticks: forces (K, N, 3) [N], cone use (K, N); a NaN row: no force there.

    The arrow is cleared at a tick without force; origins and thickness are static.
    """
    forces = np.asarray(forces_rows, dtype=float)
    use = np.asarray(cone_use_rows, dtype=float)
    count, f = len(forces), problem.frames
    solved = ~np.isnan(forces[:, 0, 0])
    for i, name in enumerate(names):
        target = f"{paths.clamp(name)}/force"
        rows = [forces[k, i][None] if ok else np.empty((0, 3)) for k, ok in enumerate(solved)]
        rgb = [colors.cone_use_rgb(use[k, i]) if ok else np.empty((0, 3), np.uint8)
               for k, ok in enumerate(solved)]
        moving.log_rows(
            rec, target, index, rr.Arrows3D, count, lengths=solved.astype(int),
            static={"origins": [f.positions[i]], "radii": [scale.arrow_radius_m]},
            vectors=[r / scale.newtons_per_metre for r in rows], colors=rgb,
        )
        moving.log_values(
            rec, target, index, count,
            force_N=[r.reshape(-1) for r in rows],
            normal_force_N=[r @ f.normals[i] for r in rows],
            cone_use=[use[k, i:i + 1] if ok else [] for k, ok in enumerate(solved)],
        )


def log_iterates(rec, index, problem, names, forces_rows, scale: Scale) -> None:
    """The iterate's arrows (K, N, 3) [N] over the ``iteration`` timeline, one colour."""
    forces = np.asarray(forces_rows, dtype=float)
    for i, name in enumerate(names):
        moving.log_rows(
            rec, f"{paths.clamp(name)}/iterate_force", index, rr.Arrows3D, len(forces),
            static={"origins": [problem.frames.positions[i]], "colors": [ITERATE_RGB],
                    "radii": [0.6 * scale.arrow_radius_m]},
            vectors=forces[:, i] / scale.newtons_per_metre,
        )


def scale_text(scale: Scale, unit: str) -> str:
    """``"1 m = 200 kN"``."""
    return f"1 m = {scale.newtons_per_metre / unit_scale(unit):g} {unit}"


def legend_text(scale: Scale, unit: str) -> str:
    """``"50 kN"``: the legend arrow's force (the scale itself is in the 3D views' titles)."""
    return f"{scale.legend_force_N / unit_scale(unit):g} {unit}"


def log_legend(
    rec: rr.RecordingStream, scenario, scale: Scale, where_m=None, down=(0.0, 0.0, -1.0)
) -> None:
    """Static reference arrow of ``scale.legend_force_N`` at ``where_m`` along ``down`` (world
    frame; default beside the part's end, pointing down)."""
    radius, length = part_size(scenario)
    origin = [length / 2 + 0.3 * radius, 0.0, 0.5 * radius] if where_m is None else where_m
    rec.log(
        paths.LEGEND,
        rr.Arrows3D(
            origins=[origin],
            vectors=[
                np.asarray(down, dtype=float) * scale.legend_force_N / scale.newtons_per_metre
            ],
            colors=[LEGEND_RGB],
            radii=scale.arrow_radius_m,
            labels=[legend_text(scale, scenario.force_unit)],
            show_labels=True,
        ),
        rr.AnyValues(newtons_per_metre=scale.newtons_per_metre,
                     legend_force_N=scale.legend_force_N),
        static=True,
        strict=True,
    )


def load_arrow(wrench_N: np.ndarray, radius_m: float, unit: str) -> tuple[np.ndarray, str]:
    """The load L = -w on the part: a fixed-length arrow (0.6 R) and its label with |F| and |M|."""
    load = -np.asarray(wrench_N, dtype=float)
    force = np.linalg.norm(load[:3])
    direction = load[:3] / force if force > 0 else np.zeros(3)
    s = unit_scale(unit)
    text = (f"load {force / s:.1f} {unit}, {np.linalg.norm(load[3:]) / s:.1f} {unit} m "
            "(not to scale)")
    return 0.6 * radius_m * direction, text


def log_load(rec, scenario, wrenches_N, index: rr.TimeColumn | None = None) -> None:
    """The load at the centre of mass: one wrench (6,) static, or (K, 6) over ``index``."""
    radius, _ = part_size(scenario)
    w = np.atleast_2d(np.asarray(wrenches_N, dtype=float))
    arrows = [load_arrow(x, radius, scenario.force_unit) for x in w]
    static = {"origins": [scenario.part.center_of_mass_m], "colors": [LOAD_RGB],
              "radii": [0.012 * radius], "show_labels": True}
    line = index if index is not None else rr.TimeColumn("iteration", sequence=[0])
    if index is None:
        static.update(vectors=[arrows[0][0]], labels=[arrows[0][1]])
        rec.log(paths.LOAD, rr.Arrows3D.from_fields(**static), static=True, strict=True)
        rec.log(paths.LOAD, rr.AnyValues(load_wrench_N=-w[0]), static=True, strict=True)
        return
    moving.log_rows(rec, paths.LOAD, line, rr.Arrows3D, len(w), static=static,
                    vectors=[a[0] for a in arrows], labels=np.array([a[1] for a in arrows]))
    moving.log_values(rec, paths.LOAD, line, len(w), load_wrench_N=-w)
