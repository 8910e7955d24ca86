"""``twin check-forces SCENARIO.toml --normal-forces-kN ...``: would these forces hold the part?

Takes normal forces per clamp (e.g. measured) and reports the largest share of the
scenario's load w (or of ``--direction-N``) that they hold at the scenario's mu,
the tangential forces being free inside the friction cones. Exit 0 if they hold
the whole load, 3 if not, 2 on bad input.
"""

from __future__ import annotations

import argparse

from . import EXIT_INFEASIBLE, EXIT_OK


def _numbers(text: str, field: str, count: int | None = None) -> list[float]:
    """Comma-separated numbers, as strict as the scenario's (:func:`twin.validation.parse_numbers`:
    no ``1_0``, no full-width digits, no inf or nan)."""
    from ..validation import parse_numbers

    return parse_numbers(text, field, count)


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "check-forces",
        help="the largest share of the load that given normal forces can hold",
        description="Fixed normal forces n_i, tangential forces free in the cones: max lambda "
        "s.t. G f = lambda d, ||t_i|| <= mu n_i (clarabel). d is the scenario's load w "
        "unless --direction-N is given.",
    )
    p.add_argument("scenario", help="scenario TOML file (fixture, mu and load)")
    p.add_argument(
        "--normal-forces-kN",
        required=True,
        metavar="N1,N2,...",
        help="normal force of every clamp [kN], comma-separated, in clamp order",
    )
    p.add_argument(
        "--direction-N",
        metavar="FX,FY,FZ,MX,MY,MZ",
        help="load direction d [N, N m] instead of the scenario's w",
    )
    p.add_argument("--json", metavar="OUT.json", help="also write the result as JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from .. import load_scenario
    from ..holding import holdable_load, holding_mu, least_total_normal_force
    from ..io import write_json
    from ..report import format_table

    scenario = load_scenario(args.scenario)
    problem = scenario.problem()
    normals_N = np.array(_numbers(args.normal_forces_kN, "--normal-forces-kN", problem.count)) * 1e3
    direction = None
    if args.direction_N is not None:
        direction = np.array(_numbers(args.direction_N, "--direction-N", 6))
    check = holdable_load(problem, normals_N, direction)
    d = check.direction_N
    use = check.cone_use(problem.mu)
    tangential = (
        np.linalg.norm(check.x[:, 1:], axis=1) * problem.scale / 1e3
        if check.x is not None
        else np.full(problem.count, np.nan)
    )
    rows = [
        [
            name,
            f"{scenario.angles_deg[i]:.2f}",
            f"{normals_N[i] / 1e3:.3f}",
            f"{tangential[i]:.3f}",
            f"{100 * use[i]:.1f}",
        ]
        for i, name in enumerate(problem.names)
    ]
    what = "w (the scenario's load)" if direction is None else "d (--direction-N)"
    print(
        f"{scenario.name}: {problem.count} clamps, mu = {problem.mu:g}; load {what} = "
        f"({', '.join(f'{v:g}' for v in d[:3])}) N, ({', '.join(f'{v:g}' for v in d[3:])}) N m"
    )
    print(
        format_table(
            ["clamp", "angle [deg]", "normal [kN]", "tangential at max [kN]", "cone use [%]"], rows
        )
    )
    mu_needed = holding_mu(problem, normals_N, direction)
    print(f"total normal force {normals_N.sum() / 1e3:.3f} kN")
    if check.status == "unbalanced":
        print(
            "these normal forces cannot balance any multiple of the load with tangential forces "
            "inside the cones"
        )
    else:
        print(
            f"they hold {100 * check.factor:.1f} % of the load (lambda* = {check.factor:.4f}): "
            + ("it is held" if check.holds else "it is NOT held")
        )
    print(
        "smallest friction coefficient with which they would hold all of it: "
        + (f"mu = {mu_needed:.3f}" if np.isfinite(mu_needed) else "none up to 3")
    )
    least = None
    if direction is None:
        least, _ = least_total_normal_force(problem)
        print(
            f"least total normal force that can hold the load at mu = {problem.mu:g}: "
            f"{least / 1e3:.3f} kN"
        )
    if args.json:
        write_json(
            args.json,
            {
                "scenario": scenario.name,
                "mu": problem.mu,
                "status": check.status,
                "holds": check.holds,
                "factor": None if check.status == "unbalanced" else check.factor,
                "direction_N": d.tolist(),
                "normal_forces_N": normals_N.tolist(),
                "tangential_forces_N": (tangential * 1e3).tolist() if check.x is not None else None,
                "cone_use": use.tolist() if check.x is not None else None,
                "mu_needed": None if not np.isfinite(mu_needed) else mu_needed,
                "least_total_normal_force_N": least,
            },
        )
    return EXIT_OK if check.holds else EXIT_INFEASIBLE
