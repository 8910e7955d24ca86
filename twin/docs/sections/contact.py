"""docs/contact.md: point, soft (fixed e) and patch contact on the paper's two examples.

:func:`contact_comparison` computes the numbers (one pipeline run per example and model, the
felt patch at each answer's normal forces and the arms' wrist pose); the section formats them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..compare import Tolerance
from ..registry import section
from .common import md_table

MODELS = ("point", "soft", "patch")
EXAMPLES = ("paper-15t", "experiment-2t")


@dataclass(frozen=True)
class ContactRow:
    """One example under one contact model.

    Attributes:
        example, model: The scenario and ``fixture.contact_model``.
        phi: phi* of Eq. 14 [the scenario's force unit].
        total_normal_N: Sum of the normal forces [N].
        peak_pressure_Pa: The largest skin pressure over the pads (the felt patch at each pad's
            normal force and the wrist's adapt and tilt angles) [Pa].
        torsion_share: Largest |m_n / e| / (mu f_n) over the pads: the share of each pad's
            friction ellipse its torsion takes (0 for point contact).
        e_m: (smallest, largest) torsion length e used [m] (None for point contact).
        cop_travel_m: Largest distance of a centre of pressure from its pad's centre [m].
        spanning: Pads whose patch reaches both sides of the pad (no longer a strip).
        crushed: Pads whose felt is compressed past its allowed compression.
        sensor_ratio: (smallest, largest) over the pads of p(centre) L W / f_n: what a small
            sensor at the pad centre reads against the resultant spread over the pad.
        strip_limit_N: The normal force at which a centred strip reaches the pad's sides,
            2 L k (W/2)^3 / (3 R) [N].
    """

    example: str
    model: str
    phi: float
    total_normal_N: float
    peak_pressure_Pa: float
    torsion_share: float
    e_m: tuple[float, float] | None
    cop_travel_m: float
    spanning: int
    crushed: int
    sensor_ratio: tuple[float, float]
    strip_limit_N: float
    force_unit: str


def contact_comparison(scenarios: dict) -> list[ContactRow]:
    """The comparison of :data:`MODELS` on the given scenarios (name -> Scenario)."""
    from ...contact.patch import felt_patch
    from ...pipeline import run

    rows = []
    for name, base in scenarios.items():
        for model in MODELS:
            s = base.updated({"fixture.contact_model": model})
            o = run(s)
            r = o.result
            fn = r.normal_forces_N
            pad, felt = s.pad(), s.felt()
            # the pad's turn against the skin: the arm statics' wrist angles, with the felt's
            # rocking stiffness beside the wrist springs (both resist the same turn, the arm
            # model's point felt has none): q K_wrist / (K_wrist + k_rock)
            q = o.statics.q
            flat = felt_patch(fn, s.contact_radii_m, pad, felt)
            wrist = o.arms.arrays.stiffness[:, :2]
            turn = q[:, 1:3] * wrist / (wrist + flat.rocking_stiffness_Nm_per_rad)
            patch = felt_patch(fn, s.contact_radii_m, pad, felt, adapt_rad=turn[:, 0],
                               tilt_rad=turn[:, 1])
            if r.torsion_Nm is not None:
                e = np.broadcast_to(np.asarray(r.problem.torsion_length_m, float), fn.shape)
                share = float(np.max(np.abs(r.torsion_Nm) / (e * s.fixture.mu * fn)))
                e_range: tuple[float, float] | None = (float(e.min()), float(e.max()))
            else:
                share, e_range = 0.0, None
            centre = felt.pressure(patch.centre_compression_m)
            sensor = centre * pad.area_m2 / fn
            k = felt.foundation_modulus_Pa_per_m
            radius = float(s.contact_radii_m.mean())
            strip = 2.0 * pad.length_m * k * (0.5 * pad.width_m) ** 3 / (3.0 * radius)
            rows.append(ContactRow(
                name, model, float(r.objective), float(fn.sum()),
                float(patch.peak_pressure_Pa.max()), share, e_range,
                float(np.linalg.norm(patch.centre_of_pressure_m, axis=1).max()),
                int(patch.spans_width.sum()),
                int((patch.max_compression_m > felt.allowed_compression_m).sum()),
                (float(sensor.min()), float(sensor.max())),
                strip, r.force_unit))
    return rows


@section("contact-comparison", tolerance=Tolerance(rel=1e-4, why="Clarabel-free Newton "
         "optima and the patch's quadrature: the last digits move with the platform's libm"))
def comparison(runs) -> str:
    """Point, soft (fixed e) and patch contact on paper-15t and experiment-2t."""
    rows = contact_comparison({name: runs.scenario(name) for name in EXAMPLES})
    table = []
    for row in rows:
        e = "" if row.e_m is None else f"{1e3 * row.e_m[0]:.1f} to {1e3 * row.e_m[1]:.1f}"
        table.append([row.example, row.model, f"{row.phi:.4f}",
                      f"{row.total_normal_N / 1e3:.3f}", e,
                      f"{100 * row.torsion_share:.1f}", f"{row.peak_pressure_Pa / 1e6:.3f}",
                      f"{1e3 * row.cop_travel_m:.2f}", f"{row.spanning} of 8",
                      f"{row.crushed} of 8",
                      f"{row.sensor_ratio[0]:.2f} to {row.sensor_ratio[1]:.2f}"])
    text = md_table(["example", "model", "phi* [kN]", "total normal [kN]", "e [mm]",
                     "torsional share [%]", "peak skin pressure [MPa]",
                     "centre-of-pressure travel [mm]", "pads past the strip",
                     "felt past its allowed compression", "centre sensor / (f_n / L W)"], table,
                    "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    strip = rows[0].strip_limit_N
    by = {(r.example, r.model): r for r in rows}
    p15, s15, e2 = by[("paper-15t", "patch")], by[("paper-15t", "soft")], by[
        ("experiment-2t", "patch")]
    assert p15.e_m is not None and e2.e_m is not None
    sensors = [r.sensor_ratio for r in rows]
    text += (
        f"\nThe patch stops being a strip inside the pad at {strip / 1e3:.2f} kN (a centred "
        f"strip's half-width a = (3 R f_n / (2 L k))^(1/3) reaches W/2). The patch model's e is "
        f"{1e3 * p15.e_m[0]:.1f} to {1e3 * p15.e_m[1]:.1f} mm on paper-15t and "
        f"{1e3 * e2.e_m[0]:.1f} to {1e3 * e2.e_m[1]:.1f} mm on experiment-2t, against the "
        f"fixed 30 mm: with the longer e the optimizer carries more of paper-15t's moment in "
        f"torsion (the largest torsional share {100 * s15.torsion_share:.1f} % with soft "
        f"contact, {100 * p15.torsion_share:.1f} % with the patch) and phi* moves by "
        f"{100 * (p15.phi / s15.phi - 1):+.2f} %. A sensor at the pad centre reads "
        f"{min(a for a, _ in sensors):.2f} to {max(b for _, b in sensors):.2f} times the "
        f"resultant spread over the pad.")
    return text + "\n"


@section("patch-speed")
def patch_speed(runs) -> str:
    """The patch model's and the bounds' speed (benchmarks/patch_speed.py's saved runs)."""
    t = runs.timings

    def s(key: str, spec: str = ".2f", unit: str = "") -> str:
        return t.span("patch_speed", key).text(spec, unit)

    span = t.span("patch_speed", "patch solve [ms]")
    rows = [
        ["paper-15t, `contact_model = \"patch\"` (its rounds until e settles)",
         f"{s('patch solve [ms]', '.2f', 'ms')} in {s('patch rounds', '.0f')} rounds",
         f"{s('patch / point', '.1f')} x the point model's {s('point solve [ms]', '.2f', 'ms')}"],
        ["the same, first call of the process (the PatchTable built)",
         s("patch first call [ms]", ".0f", "ms"), ""],
        ["experiment-2t on a 4 mm wall, `paper` with a binding deflection bound",
         s("bounded paper [ms]", ".1f", "ms"), f"{s('bounded / unbounded', '.1f')} x unbounded"],
        ["`twin window` experiment-2t (8 clamps, 1 case)", s("window [ms]", ".0f", "ms"), ""],
    ]
    return (md_table(["what", "median", "against"], rows, "|---|---:|---|")
            + f"\n{span.runs} runs on {span.machine} (medians per run, the range over the runs).\n")
