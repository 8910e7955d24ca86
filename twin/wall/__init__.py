"""The part's thin wall under the clamp pads: how far it deflects and how hard it is stressed.

- :mod:`twin.wall.parameters`: :class:`Wall` (thickness, E, nu, frames), :class:`Frame`,
  :class:`Layout` (the clamps' angles and axial positions), :class:`Footprint` (how a pad's force
  is spread on the wall).
- :mod:`twin.wall.ring`: the thin ring under radial and tangential point or patch loads
  (Fourier series; Roark's closed forms are its checks).
- :mod:`twin.wall.shell`: the cylinder as a thin shell, simply supported at its ends: the Navier
  series with Flügge's kinematics.
- :mod:`twin.wall.fe`: the same cylinder by finite elements (pyfe3d Quad4), the series' check.
- :mod:`twin.wall.influence`: deflection and stress at every pad per unit clamp force (linear
  rows D, S for the optimizer), cached in memory; :mod:`twin.wall.cache` keeps them on disk.

The numerical modules do no I/O; only :mod:`twin.wall.cache` reads and writes files.
"""

from .influence import (
    VON_MISES_FACTOR,
    WallInfluence,
    clear_cache,
    to_wall_basis,
    wall_basis,
    wall_influence,
)
from .parameters import Footprint, Frame, Layout, Wall
from .ring import Ring, RingResult, equal_loads_deflection, ring_response
from .shell import ShellSeries

__all__ = [
    "VON_MISES_FACTOR",
    "Footprint",
    "Frame",
    "Layout",
    "Ring",
    "RingResult",
    "ShellSeries",
    "Wall",
    "WallInfluence",
    "clear_cache",
    "equal_loads_deflection",
    "ring_response",
    "to_wall_basis",
    "wall_basis",
    "wall_influence",
]
