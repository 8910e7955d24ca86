r"""Colours, one meaning each, in every recording (pure numpy).

==================  =======================================================================
colour              meaning
==================  =======================================================================
blue (light->deep)  a cylinder's pressure within the supply, 0 -> the supply (arm bodies,
                    pressure bars)
red                 a cylinder that needs more than the supply: the arms cannot deliver it
green->yellow->     a force's cone use :math:`u_i = \|f_{t,i}\| / (\mu f_{z,i})`, 0 -> 50 %
orange              -> on the cone (force arrows, friction cones, normal-force bars)
magenta             a pad that slips (pads, their labels and cone-use bars)
cyan                the optimizer's forces where they are not what the clamps do: its targets
                    beside the delivered forces, its iterate in a solve
violet              what loads the part from outside: gravity and the load L = -w
white               the displaced part of a forward check (exaggerated)
dark grey           a lost clamp (its bar's marker below the axis)
light grey          no meaning: labels, the scale arrow, the supply band, a sticking pad
==================  =======================================================================

Plot lines are the exception: their colours name the clamps (the legend says which). Every
function returns uint8 RGB rows, (N, 3); :data:`MEANINGS` is the table above, for the docs.
"""

from __future__ import annotations

import numpy as np

CONE_USE_STOPS = ((0.0, (40, 175, 80)), (0.5, (235, 200, 40)), (1.0, (250, 120, 20)))
"""(cone use, RGB) stops: green, yellow, orange (on the cone; no red)."""

PRESSURE_STOPS = ((0.0, (175, 190, 210)), (0.6, (80, 130, 215)), (1.0, (40, 65, 175)))
"""(pressure / supply, RGB) stops within the supply: light grey-blue, blue, deep blue."""

OVER_SUPPLY_RGB = (215, 35, 35)
"""An arm whose cylinder needs more than the supply pressure: the only red."""
SUPPLY_RTOL = 1e-4
"""A pressure within this share of the supply is at the supply, not over it (a chamber that the
valve has filled to the supply reads a few ppm above it after the integration)."""


def over_supply(pressure_Pa, supply_Pa) -> np.ndarray:
    """(N,) bool: more than the supply (beyond :data:`SUPPLY_RTOL`); NaN is not over."""
    p = np.atleast_1d(np.asarray(pressure_Pa, dtype=float))
    return p > np.broadcast_to(np.asarray(supply_Pa, dtype=float), p.shape) * (1 + SUPPLY_RTOL)

CONE_ALPHA = 70
"""Opacity of a friction cone (0..255)."""

SLIP_RGB = (225, 60, 200)
"""A pad that slips: magenta."""
OPTIMIZER_RGB = (40, 200, 225)
"""The optimizer's forces beside what the clamps do (targets, the iterate): cyan."""
LOAD_RGB = (160, 110, 245)
"""Gravity and the load on the part: violet."""
DISPLACED_RGB = (245, 245, 245)
"""The displaced part: white."""
LOST_RGB = (70, 70, 78)
"""A lost clamp's marker: dark grey."""
STICK_RGB = (125, 125, 135)
"""A pad that sticks: the neutral grey of labels and felt (no meaning of its own)."""
NEUTRAL_RGB = (200, 200, 205)
"""Labels, the scale arrow, the supply band: light grey, no meaning."""

MEANINGS = (
    ("blue, light to deep", ("a cylinder's pressure within the supply, from 0 to the supply "
     "(arm bodies, pressure bars)")),
    ("red", "a cylinder that needs more than the supply: the arms cannot deliver that force"),
    ("green, yellow, orange", ("a force's cone use, 0, 50 %, on the cone (force arrows, "
     "friction cones, normal-force bars)")),
    ("magenta", "a pad that slips (its pad plate and felt, its label, its cone-use bar)"),
    ("cyan", ("the optimizer's forces beside what the clamps do: its targets in a forward "
     "check or a roll, its iterate in a solve")),
    ("violet", "what loads the part from outside: gravity and the load L = -w"),
    ("white", "the displaced part of a forward check (exaggerated)"),
    ("dark grey", "a lost clamp: a short bar below the axis at its number"),
    ("light grey", "no meaning: labels, the scale arrow, the supply band, a pad that sticks"),
)
"""(colour, meaning) rows, as docs/recordings.md states them."""


def _ramp(values: np.ndarray, stops) -> np.ndarray:
    x = np.array([s for s, _ in stops])
    rgb = np.array([c for _, c in stops], dtype=float)
    v = np.clip(np.asarray(values, dtype=float), x[0], x[-1])
    return np.rint(np.stack([np.interp(v, x, rgb[:, k]) for k in range(3)], axis=-1)).astype(
        np.uint8
    )


def cone_use_rgb(cone_use) -> np.ndarray:
    """Colour of each cone use (N,) -> (N, 3); NaN and inf (no normal force) are on the cone."""
    u = np.atleast_1d(np.asarray(cone_use, dtype=float))
    return _ramp(np.where(np.isfinite(u), u, 1.0), CONE_USE_STOPS)


def pressure_rgb(pressure_Pa, supply_Pa) -> np.ndarray:
    """Colour of each arm by its pressure against its supply, (N,) -> (N, 3); red when over."""
    p = np.atleast_1d(np.asarray(pressure_Pa, dtype=float))
    ratio = p / np.broadcast_to(np.asarray(supply_Pa, dtype=float), p.shape)
    rgb = _ramp(np.where(np.isfinite(ratio), ratio, 0.0), PRESSURE_STOPS)
    rgb[over_supply(p, supply_Pa) | np.isinf(ratio)] = OVER_SUPPLY_RGB
    return rgb


def slip_rgb(slipping, otherwise) -> np.ndarray:
    """Magenta where a pad slips, else ``otherwise`` (N, 3) (or one RGB), (N, 3)."""
    slipping = np.atleast_1d(np.asarray(slipping, dtype=bool))
    other = np.broadcast_to(np.asarray(otherwise, dtype=np.uint8), (len(slipping), 3))
    return np.where(slipping[..., None], SLIP_RGB, other).astype(np.uint8)


def stick_slip_rgb(slipping, stick=STICK_RGB) -> np.ndarray:
    """A pad's colour (N,) -> (N, 3): magenta where it slips, else grey."""
    return slip_rgb(slipping, stick)


def cone_tint(rgb) -> np.ndarray:
    """A friction cone's colour: its arrow's (N, 3), half-way to white, translucent (N, 4)."""
    light = np.rint(0.5 * np.asarray(rgb, dtype=float) + 0.5 * 255).astype(np.uint8)
    return rgba(light, CONE_ALPHA)


def rgba(rgb, alpha: int) -> np.ndarray:
    """RGB rows (..., 3) with an alpha channel (0..255) appended, (..., 4) uint8."""
    rgb = np.asarray(rgb, dtype=np.uint8)
    a = np.full(rgb.shape[:-1] + (1,), alpha, dtype=np.uint8)
    return np.concatenate([rgb, a], axis=-1)
