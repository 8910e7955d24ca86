"""Does committed text still say what a fresh run says? Numbers within a tolerance, words equal.

Both texts are split into numbers and the words between them. The words must be equal (runs
of white space count as one space); so must the count of numbers; each committed number
``a`` must match its fresh one ``b``:

    |a - b| <= rel * max(|a|, |b|) + units * u

with ``u`` the unit of the committed number's last printed digit (``2.73`` -> 0.01,
``13,240`` -> 1, ``6.4e-14`` -> 1e-15). The default tolerance (``rel = 0``, ``units = 0``) asks
for the same printed value: a number edited by hand fails, a rerun on the same machine passes.
A section whose numbers move between machines (an iteration count, a time) states a wider one.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

NUMBER = re.compile(
    r"(?<![\w.])[-+]?(?:\d{1,3}(?:,\d{3})+|\d+)(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w])"
)
"""A number as the docs print it: ``-3``, ``0.632``, ``13,240`` (thousands), ``1e-14``; not the
digits inside a word (``clamp_3``, ``Eq14``, ``x50``) or a version (``0.41``'s dot is fine)."""


@dataclass(frozen=True)
class Tolerance:
    """How far a committed number may be from a fresh one (see the module docstring).

    With ``residuals``, a number printed in scientific notation with an exponent of -5 or less
    (a residual, a gap, a spread at the rounding floor: noise by nature) matches a fresh one
    within a factor of 10; every other number of the section keeps ``rel`` and ``units``.
    """

    rel: float = 0.0
    units: float = 0.0
    why: str = "the printed value is reproduced exactly"
    residuals: bool = False

    def allows(self, committed: str, fresh: str) -> bool:
        a, b = value(committed), value(fresh)
        if self.residuals and is_residual(committed) and is_residual(fresh):
            return a * b > 0 and 0.1 <= a / b <= 10.0 or a == b
        slack = self.rel * max(abs(a), abs(b)) + self.units * last_unit(committed)
        return abs(a - b) <= slack * (1 + 1e-9)  # 2.74 - 2.73 is 0.01 and a few bits


EXACT = Tolerance()


def is_residual(text: str) -> bool:
    """Printed as ``x.ye-N`` with N >= 5."""
    _, e, exponent = text.lower().partition("e")
    return bool(e) and int(exponent) <= -5


RESIDUALS = Tolerance(residuals=True, why="residuals and gaps at the rounding floor (x.ye-N, "
                      "N >= 5) move with the last bits of the arithmetic: within a factor of 10; "
                      "every other number exactly")


def value(text: str) -> float:
    return float(text.replace(",", ""))


def last_unit(text: str) -> float:
    """The unit of the last printed digit: ``2.73`` -> 0.01, ``6.4e-14`` -> 1e-15."""
    mantissa, _, exponent = text.replace(",", "").lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def split(text: str) -> tuple[list[str], list[str]]:
    """(the words between the numbers, white space collapsed; the numbers), len(words) =
    len(numbers) + 1."""
    numbers = NUMBER.findall(text)
    words = [" ".join(part.split()) for part in NUMBER.split(text)]
    return words, numbers


@dataclass(frozen=True)
class Difference:
    """One place where the committed text does not say what the fresh one says."""

    where: str
    committed: str
    fresh: str
    context: str

    def __str__(self) -> str:
        return f"{self.where}: {self.committed!r} where a fresh run says {self.fresh!r} " \
               f"(in {self.context!r})"


def differences(committed: str, fresh: str, tolerance: Tolerance = EXACT,
                where: str = "text") -> list[Difference]:
    """Every difference beyond ``tolerance`` (empty: the committed text is today's)."""
    words_a, numbers_a = split(committed)
    words_b, numbers_b = split(fresh)
    if words_a != words_b:
        k = next(i for i, (a, b) in enumerate(zip(words_a + [""], words_b + [""])) if a != b)
        a, b = (words_a + [""])[k], (words_b + [""])[k]
        return [Difference(where, _clip(a), _clip(b), "the words around the numbers")]
    found = []
    for k, (a, b) in enumerate(zip(numbers_a, numbers_b)):
        if not tolerance.allows(a, b):
            context = f"{words_a[k][-40:]} {a} {words_a[k + 1][:40]}".strip()
            found.append(Difference(where, a, b, context))
    return found


def _clip(text: str, width: int = 120) -> str:
    return text if len(text) <= width else text[:width] + "..."
