"""Small helpers the sections share: units for display, Markdown tables, thousands."""

from __future__ import annotations


def kN(newtons: float) -> float:
    return float(newtons) / 1e3


def bar(pascals: float) -> float:
    return float(pascals) / 1e5


def thousands(count: int) -> str:
    """13240 -> ``13,240``."""
    return f"{int(count):,}"


def md_table(headers: list[str], rows: list[list[str]], rule: str | None = None) -> str:
    """A Markdown table; ``rule`` the alignment line (default: all left)."""
    rule = rule or "|" + "---|" * len(headers)
    lines = ["| " + " | ".join(headers) + " |", rule]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def sci(value: float, digits: int = 1) -> str:
    """Scientific notation without padding: 1e-09 -> ``1e-9``, 6.4e-14 -> ``6.4e-14``."""
    mantissa, exponent = f"{value:.{digits}e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{mantissa}e{int(exponent)}"


def runs_text(count: int) -> str:
    """``1 run``, ``3 runs``."""
    return f"{count} run" + ("" if count == 1 else "s")
