"""On-disk cache of influence matrices (the thin I/O layer around :mod:`twin.wall.influence`).

An FE influence matrix takes seconds to tens of seconds, the series one about a second. Both
are kept per (layout, wall, footprints, method, resolution) in ``$TWIN_CACHE_DIR/wall`` or the
user cache directory (``$XDG_CACHE_HOME/twin/wall``, default ``~/.cache/twin/wall``): one
``.npz`` file per key, named by the SHA-256 of the key's text. The key is stored in the file and
compared on load, so a collision or a foreign file is recomputed, never used. Look-ups go
memory, then disk, then compute (and write).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np

from .influence import WallInfluence, _footprints, cache_key, cached, remember, wall_influence
from .parameters import Footprint, Layout, Wall

_ARRAYS = ("radial_m_per_N", "distortion_m_per_N", "stress_Pa_per_N", "stations_m",
           "ring_angles_rad", "ring_radial_m_per_N", "ring_distortion_m_per_N")


def default_cache_dir() -> Path:
    """``$TWIN_CACHE_DIR/wall``, else ``$XDG_CACHE_HOME/twin/wall``, else ``~/.cache/twin/wall``."""
    if os.environ.get("TWIN_CACHE_DIR"):
        return Path(os.environ["TWIN_CACHE_DIR"]) / "wall"
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "twin" / "wall"


def _path(directory: Path, key: tuple) -> Path:
    return directory / (hashlib.sha256(repr(key).encode()).hexdigest()[:32] + ".npz")


def load_wall_influence(
    layout: Layout,
    wall: Wall,
    footprint: Footprint | tuple[Footprint, ...] | None = None,
    *,
    directory: Path | str | None = None,
    **options,
) -> WallInfluence | None:
    """The influence matrices from the disk cache, or None when they are not there (or the file
    is unreadable or holds another key). Options as :func:`~twin.wall.influence.wall_influence`."""
    directory = default_cache_dir() if directory is None else Path(directory)
    footprints = _footprints(layout, footprint)
    key = cache_key(layout, wall, footprints, **options)
    path = _path(directory, key)
    if not path.exists():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            if str(data["key"]) != repr(key):
                return None
            arrays = {name: np.array(data[name]) for name in _ARRAYS}
    except (OSError, ValueError, KeyError):
        return None
    return WallInfluence(layout=layout, wall=wall, footprints=footprints,
                         method=options.get("method", "series"), **arrays)


def save_wall_influence(result: WallInfluence, *, directory: Path | str | None = None,
                        **options) -> Path:
    """Write a result to the disk cache (atomically); returns the file. Options: the resolution
    it was computed with, as :func:`~twin.wall.influence.wall_influence`."""
    directory = default_cache_dir() if directory is None else Path(directory)
    key = cache_key(result.layout, result.wall, result.footprints, result.method, **options)
    path = _path(directory, key)
    directory.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp.npz")
    np.savez(tmp, key=np.array(repr(key)), **{name: getattr(result, name) for name in _ARRAYS})
    os.replace(tmp, path)
    return path


def cached_wall_influence(
    layout: Layout,
    wall: Wall,
    footprint: Footprint | tuple[Footprint, ...] | None = None,
    *,
    directory: Path | str | None = None,
    **options,
) -> WallInfluence:
    """:func:`~twin.wall.influence.wall_influence` through the memory and the disk cache.

    Args:
        layout, wall, footprint, options: as :func:`~twin.wall.influence.wall_influence`
            (``method``, ``modes``, ``ring_points``, ``fe_elements``).
        directory: The cache directory (default :func:`default_cache_dir`).
    """
    key = cache_key(layout, wall, footprint, **options)
    hit = cached(key)
    if hit is not None:
        return hit
    loaded = load_wall_influence(layout, wall, footprint, directory=directory, **options)
    if loaded is not None:
        remember(key, loaded)
        return loaded
    result = wall_influence(layout, wall, footprint, **options)
    resolution = {k: v for k, v in options.items() if k != "method"}
    save_wall_influence(result, directory=directory, **resolution)
    return result
