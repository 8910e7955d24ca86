"""``documentation/index.html`` and ``result.png`` of a native FMU, from its cross-check run.

The page (template ``twin/data/templates/fmu/index.html.j2``, HTML-escaped) lists every
variable with its causality, type, unit, start and value reference, says how to use the FMU,
and shows the build-time cross-check run (:mod:`twin.fmu.crosscheck`) as a plot:
the FMU's result as lines, the independent reference as dots.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from .crosscheck import CheckRun

TEMPLATES = Path(__file__).resolve().parents[1] / "data" / "templates" / "fmu"

OPTIMIZER_NOTES = (
    ("Inputs: the wrench w the clamps exert on the part (object frame, G f = w) and/or the "
     "part's motion (acceleration, angular acceleration, gravity direction); they add up."),
    ("The outputs are the optimum for the inputs set so far: computed when read in "
     "Initialization Mode, after a set in Step Mode, and at doStep (every output depends on "
     "the inputs its dependencies list: direct feedthrough, no state)."),
    ("A non-finite input or an invalid parameter (status 2), a load out of range (status 2) "
     "or one that cannot be held (status 3) gives feasible = false, keeps the last feasible "
     "outputs, logs each change of status or of its cause and makes doStep return a "
     "warning; so does an arm outside its limits (pressures_within_limits false)."),
    ("doStep refuses (error, with a message) a step size <= 0 and a communication point "
     "other than the FMU's current time."),
)
PLANT_NOTES = (("Outputs in object-frame axes at the end of each step (in Initialization "
                "Mode: at the start time); no inputs. Parameters whose motions overflow the "
                "doubles are refused with a warning, the outputs kept."),)


def _panels(kind: str, count: int) -> list[tuple[str, list[str], float]]:
    """(axis label, output names, display factor) per subplot."""
    if kind == "plant":
        return [("gravity direction [1]", [f"gravity_dir_{a}" for a in "xyz"], 1.0),
                ("roll, pitch [deg]", ["roll_angle", "pitch_angle"], 180.0 / np.pi)]
    shown = range(min(count, 8))
    return [("normal force [kN]", [f"clamp_{i + 1}_normal_force" for i in shown], 1e-3),
            ("pressure [bar]", [f"clamp_{i + 1}_pressure" for i in shown], 1e-5)]


def result_plot(run: CheckRun, kind: str, count: int, title: str) -> bytes:
    """PNG: the FMU's outputs over time (lines) and the reference (dots)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = _panels(kind, count)
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels)), sharex=True)
    for ax, (label, names, factor) in zip(np.atleast_1d(axes), panels):
        for name in names:
            line, = ax.plot(run.result["time"], factor * run.result[name], label=name)
            ref = run.reference.get(name)
            if ref is not None:
                ax.plot(run.times[::5], factor * np.asarray(ref)[::5], ".", color=line.get_color())
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=4, loc="best")
    np.atleast_1d(axes)[-1].set_xlabel("time [s]")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    return buffer.getvalue()


def index_html(*, identifier: str, model_name: str, description: str, fmi: int, version: str,
               platform: str, token: str, experiment: dict, variables, kind: str,
               run: CheckRun) -> bytes:
    """The page's HTML (see the module doc)."""
    import jinja2

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), autoescape=True,
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True)
    template = env.get_template("index.html.j2")
    rows = [{"name": v.name, "causality": v.causality, "type": v.type, "unit": v.unit or "",
             "start": "" if v.start is None else v.start, "vr": vr,
             "description": v.description} for vr, v in enumerate(variables)]
    deviations = ", ".join(f"{k} {x:.1e}" for k, x in run.deviations.items())
    check_text = (f"The build-time cross-check: {len(run.times)} communication points, step "
                  f"{run.step:g} s; lines: this FMU under fmpy, dots: the independent reference "
                  f"(the twin Python API). Largest relative deviations: {deviations}. The files "
                  f"are in documentation/cross-check/.")
    return template.render(
        identifier=identifier, model_name=model_name, description=description, fmi=fmi,
        version=version, platform=platform, token=token, experiment=experiment, variables=rows,
        notes=OPTIMIZER_NOTES if kind == "optimizer" else PLANT_NOTES,
        check_text=check_text).encode("utf-8")
