"""Every error the twin raises on purpose: one root type, subclasses that carry their data.

The command line maps them to exit codes: :class:`ScenarioError` is bad input (exit 2),
:class:`InfeasibleLoad` a load no clamp force can hold (exit 3), :class:`OutputError` an
output that could not be written (exit 2), every other :class:`TwinError` exit 2.
"""

from __future__ import annotations


class TwinError(Exception):
    """Root of every error the twin raises on purpose."""


class _FieldError:
    """Mixin of an error about one named input: ``field`` and ``reason``, said as "field: reason".

    Comes before the exception bases, so ``str(error)`` is ``f"{field}: {reason}"``.
    """

    def __init__(self, field: str, reason: str):
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}")


class ScenarioError(_FieldError, TwinError, ValueError):
    """A scenario (or study) field is missing, malformed or out of range.

    Attributes:
        field: Dotted path of the offending field, e.g. ``fixture.clamps[2].angle_deg``.
        reason: What is wrong with it, in plain words.
    """


class ClampSpacingError(ScenarioError):
    """Two clamp pads closer than an arm is wide: a layout no fixture can be built to."""


class InfeasibleLoad(TwinError):
    """No clamp forces strictly inside the friction cones balance the load.

    Attributes:
        wrench_N: The load wrench w that could not be balanced, (6,) [N, N m].
        unbalanced_wrench_N: w - G f for the clamp forces f in the cones that
            come closest to w (moments weighted by 1/R), (6,) [N, N m].
        min_mu: Smallest friction coefficient with which the same clamps would
            hold the load (``inf`` if no friction coefficient would).
        mu: The friction coefficient of the scenario.
    """

    def __init__(self, message: str, *, wrench_N, unbalanced_wrench_N, min_mu: float, mu: float):
        import numpy as np

        self.wrench_N = np.asarray(wrench_N, dtype=float)
        self.unbalanced_wrench_N = np.asarray(unbalanced_wrench_N, dtype=float)
        self.min_mu = float(min_mu)
        self.mu = float(mu)
        super().__init__(message)


class SolverError(TwinError):
    """A solver was misused (unknown method, bad start) or its backend failed."""


class OutputError(TwinError):
    """An output file could not be written; what was there before is kept.

    Attributes:
        path: The output, as given.
        reason: Why, in plain words (the operating system's reason included).
        option: The command-line option that named it (``--json``), or None.
    """

    def __init__(self, path, reason: str, option: str | None = None):
        self.path = str(path)
        self.reason = reason
        self.option = option
        where = f"{self.path} ({option})" if option else self.path
        super().__init__(f"{where}: {reason}")


class ArmInputError(TwinError, ValueError):
    """Forces or gravity handed to the arm statics have the wrong shape or are not finite."""


class RecordingError(TwinError):
    """A recording could not be written completely (the previous file, if any, is kept)."""


class RecordingInputError(_FieldError, RecordingError, ValueError):
    """An argument of a recorder is malformed.

    Attributes:
        field: Name of the offending argument, e.g. ``timeline_values``.
        reason: What is wrong with it, in plain words.
    """


class CapacityExceeded(InfeasibleLoad):
    """The friction cones hold the load, but no clamp force the arms can deliver does.

    Raised by the ``paper-limited`` objective (:mod:`twin.objectives`) when the load needs
    more than the arms' capacity (supply pressure, rod-force rating); the CLI exits 3.
    ``unbalanced_wrench_N`` is zero (the cones alone hold the load) and ``min_mu`` NaN.

    Attributes:
        supply_pressure_Pa: The arms' supply pressure [Pa] (the largest, if they differ).
        min_supply_pressure_Pa: The least supply pressure that holds the load with these
            arms (the ``min-pressure`` solution's peak) [Pa].
        remedies: Clamp name -> the arm limits' messages at the least-pressure forces, each
            with its remedy (the smallest ISO 15552 bore at the lever ratio, the smallest
            lever ratio with the bore: :mod:`twin.arm.limits`).
        report: The part the JSON and text reports add (``json_fields()``, ``text_lines()``),
            or None.
    """

    def __init__(self, message: str, *, wrench_N, mu: float, supply_pressure_Pa: float,
                 min_supply_pressure_Pa: float, remedies: dict, report=None):
        super().__init__(message, wrench_N=wrench_N, unbalanced_wrench_N=[0.0] * 6,
                         min_mu=float("nan"), mu=mu)
        self.supply_pressure_Pa = float(supply_pressure_Pa)
        self.min_supply_pressure_Pa = float(min_supply_pressure_Pa)
        self.remedies = dict(remedies)
        self.report = report


class FmuError(TwinError):
    """An FMU could not be built, failed validation, or could not be run."""


class CompilerError(FmuError):
    """No C compiler was found for a native FMU, or it failed on the FMU's sources."""
