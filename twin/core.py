r"""The compiled core (``twin/native``, C99) from Python: cffi's ``lib`` and ``ffi``, and the
few helpers every caller uses to hand the core numpy arrays without copying them.

How a C function reaches Python (docs/ARCHITECTURE.md has the whole page):

1. it is declared once, in one of the core's public headers (``twin_core.h``, ``arm.h``,
   ``margin.h``, ``objectives.h``, ``loop.h``, ``coulomb.h``);
2. ``pip install`` runs cffi on those headers (``twin/native/build_core.py``: API mode, out of
   line) and compiles the extension ``twin._core`` from them and the core's C files;
3. here ``lib.twin_<name>`` calls it: Python ints and floats pass as C numbers, arrays as
   pointers to their data (:func:`doubles`, :func:`ints`: ``ffi.from_buffer`` views, no copy),
   structs are ``ffi.new("twin_info *")`` and are read by field name (``info.status``,
   ``info.nu``; :func:`array` turns an array field into numpy).

The native FMUs compile the same C files (without this layer: no Python on their hosts).
cffi releases the GIL during every call. Scratch memory (workspaces) is cached per thread
(:func:`workspace`, :func:`objective_work`), so no call allocates it again.

Modules that call the core import this one, never ``twin._core``.
"""

from __future__ import annotations

import threading
from typing import Any

import numpy as np

from ._core import ffi, lib

__all__ = ["STATUS", "array", "doubles", "ffi", "fixture", "ints", "lib", "loop_jacobian",
           "loop_rhs", "loop_size", "margin_work", "objective_work", "record_dtype", "records",
           "return_map", "workspace", "writable"]

STATUS = {
    lib.TWIN_CONVERGED: "converged",
    lib.TWIN_MAX_ITER: "max-iterations",
    lib.TWIN_STALLED: "stalled",
    lib.TWIN_NOT_INTERIOR: "not-interior",
    lib.TWIN_INVALID: "invalid",
}
"""Names of the core's status codes (``enum twin_status``, twin_core.h)."""


_F64, _INT = np.dtype(np.float64), np.dtype(np.intc)
_DOUBLES, _CINTS = ffi.typeof("double[]"), ffi.typeof("int[]")
_from_buffer = ffi.from_buffer  # (ctype, array, require_writable), positional: the fast call


def _refuse(a: Any, dtype: np.dtype, count: int | None, name: str, out: bool) -> ValueError:
    """Why ``a`` cannot be handed to the core as ``count`` values of ``dtype``."""
    if not (isinstance(a, np.ndarray) and a.dtype == dtype):
        got = (f"{a.dtype} array of shape {a.shape}" if isinstance(a, np.ndarray)
               else type(a).__name__)
        return ValueError(f"{name}: expected a C-contiguous {dtype.name} array, got {got}")
    if not a.flags.c_contiguous:
        return ValueError(f"{name}: expected a C-contiguous {dtype.name} array, got strides "
                          f"{a.strides}")
    if out and not a.flags.writeable:
        return ValueError(f"{name}: the core writes this array, and it is read-only")
    return ValueError(f"{name}: expected {count} values, got {a.size}")


def _view(ctype: Any, a: Any, dtype: np.dtype, count: int | None, name: str, out: bool) -> Any:
    """``ffi.from_buffer`` onto an array of the right dtype, contiguity, size (and for ``out``
    writability), else the ValueError that names the argument. The checks cost a few
    hundred nanoseconds: the core itself cannot tell a short or strided buffer."""
    if a.__class__ is np.ndarray and a.dtype is dtype:  # the common case: numpy's own dtype
        try:
            view = _from_buffer(ctype, a, out)
        except ValueError:  # strided, or read-only where the core writes
            raise _refuse(a, dtype, count, name, out) from None
        if count is None or len(view) == count:
            return view
    elif isinstance(a, np.ndarray) and a.dtype == dtype and a.flags.c_contiguous:
        return _view(ctype, np.asarray(a, dtype=dtype), dtype, count, name, out)
    raise _refuse(a, dtype, count, name, out)


def doubles(a: Any, count: int | None = None, name: str = "array") -> Any:
    """A ``double *`` onto a C-contiguous float64 numpy array's data (no copy).

    Args:
        a: The array (any shape; the core sees it flat, row-major).
        count: The number of values the core will read, or None (not checked).
        name: The argument's name, for the error.

    Raises:
        ValueError: not a C-contiguous float64 array, or not ``count`` values.
    """
    return _view(_DOUBLES, a, _F64, count, name, False)


def writable(a: Any, count: int | None = None, name: str = "array") -> Any:
    """:func:`doubles` for an array the core writes (a read-only one is refused)."""
    return _view(_DOUBLES, a, _F64, count, name, True)


def ints(a: Any, count: int | None = None, name: str = "array", *, out: bool = False) -> Any:
    """An ``int *`` onto a C-contiguous int32 (C int) numpy array; ``out``: the core writes it."""
    return _view(_CINTS, a, _INT, count, name, out)


def array(field: Any) -> np.ndarray:
    """A C array field of a struct (``info.nu``) as a new numpy array (a copy)."""
    return np.frombuffer(ffi.buffer(field), dtype=np.float64).copy()


_DTYPES: dict[str, np.dtype] = {}
_SCALARS = {"int": np.intc, "double": np.float64}


def record_dtype(ctype: str) -> np.dtype:
    """The numpy structured dtype of a C struct of ints, doubles and arrays of them, its
    fields named, placed and sized as cffi reads the struct from the header."""
    dtype = _DTYPES.get(ctype)
    if dtype is None:
        names, formats, offsets = [], [], []
        for name, field in ffi.typeof(ctype).fields:
            kind = field.type
            if kind.kind == "array":
                formats.append((_SCALARS[kind.item.cname], (kind.length,)))
            else:
                formats.append(_SCALARS[kind.cname])
            names.append(name)
            offsets.append(field.offset)
        dtype = np.dtype({"names": names, "formats": formats, "offsets": offsets,
                          "itemsize": ffi.sizeof(ctype)})
        _DTYPES[ctype] = dtype
    return dtype


def records(structs: Any, ctype: str) -> np.ndarray:
    """The structs of a cdata array (``ffi.new("twin_info[]", B)``) as a numpy structured
    array over the same memory (no copy; it keeps the structs alive): ``records(infos,
    "twin_info")["phi"]`` is every case's phi, ``["nu"]`` their (B, 6) multipliers."""
    return np.frombuffer(ffi.buffer(structs), dtype=record_dtype(ctype))


def fixture(problem: Any) -> Any:
    """The core's ``twin_fixture`` of a :class:`~twin.problem.ForceProblem` (cached on it).

    The struct points into the problem's G_i blocks (N, 6, k + 1), which the cache keeps
    alive; problems that share a fixture (``with_load``) share it.
    """
    cached = problem.__dict__.get("_core_fixture")
    if cached is None:
        blocks = np.ascontiguousarray(problem.blocks, dtype=np.float64)
        view = ffi.from_buffer("double[]", blocks)
        struct = ffi.new("twin_fixture *", {
            "count": problem.count, "size": problem.size, "mu": float(problem.mu),
            "wp": float(problem.wp), "wi": float(problem.wi), "blocks": view})
        cached = (struct, view, blocks)
        problem.__dict__["_core_fixture"] = cached
    return cached[0]


_local = threading.local()


def workspace(count: int, size: int, rows: int = 0) -> Any:
    """A ``twin_workspace`` for ``count`` contacts of ``size`` components and ``rows`` rows,
    this thread's (a workspace is not shared between threads running at once); reused, and
    grown when a call needs more."""
    held = getattr(_local, "workspace", None)
    if held is None or held[1] < count or held[2] < size or held[3] < rows:
        if held is not None:
            count, size, rows = max(count, held[1]), max(size, held[2]), max(rows, held[3])
        pointer = lib.twin_workspace_new(count, size, rows)
        if pointer == ffi.NULL:
            raise MemoryError(f"twin_workspace_new({count}, {size}, {rows})")
        held = (ffi.gc(pointer, lib.twin_workspace_free), count, size, rows)
        _local.workspace = held
    return held[0]


def objective_work(count: int, size: int) -> Any:
    """This thread's ``twin_objective_work`` for ``count`` contacts of ``size`` components."""
    held = getattr(_local, "objective_work", None)
    if held is None or held[1] < count or held[2] < size:
        if held is not None:
            count, size = max(count, held[1]), max(size, held[2])
        pointer = lib.twin_objective_work_new(count, size)
        if pointer == ffi.NULL:
            raise MemoryError(f"twin_objective_work_new({count}, {size})")
        held = (ffi.gc(pointer, lib.twin_objective_work_free), count, size)
        _local.objective_work = held
    return held[0]


def margin_work(count: int, size: int) -> Any:
    """This thread's scratch of ``twin_margin_work_size(count, size)`` doubles (margin.h)."""
    need = int(lib.twin_margin_work_size(count, size))
    held = getattr(_local, "margin_work", None)
    if held is None or len(held[0]) < need:
        buffer = np.empty(need)
        held = (buffer, ffi.from_buffer("double[]", buffer))
        _local.margin_work = held
    return held[1]


# --- the dynamic twin's closed loop (loop.h) ---------------------------------------------

_loop_view: tuple[Any, Any, Any, int] = (None, None, None, 0)


def loop_size(n: int, knots: int, segments: int) -> int:
    """Doubles of a closed loop's ``params`` buffer (``twin_loop_size``)."""
    return int(lib.twin_loop_size(n, knots, segments))


def _loop(params: np.ndarray) -> tuple[Any, Any, Any, int]:
    """(params, its ``twin_loop`` view, the buffer view, N); the last one's kept (a roll calls
    with one params buffer thousands of times, and it holds the buffer alive)."""
    global _loop_view
    held = _loop_view
    if held[0] is not params:
        view = doubles(params, None, "params")
        loop = ffi.new("twin_loop *")
        if lib.twin_loop_view(view, params.size, loop) < 0:
            raise ValueError("params: not a closed loop's buffer (loop.h)")
        held = _loop_view = (params, loop, view, int(loop.n))
    return held


def _loop_views(y: Any, coupling: Any, out: Any, n: int, size: int, name: str) -> tuple[Any, ...]:
    """Views of the loop's y (4N), coupling (N) and output (size), checked; the common case
    (numpy float64 arrays of the right sizes) in one step, the rest through :func:`_view`."""
    arrays = (y, coupling, out)
    if all(a.__class__ is np.ndarray and a.dtype is _F64 for a in arrays):
        try:
            views = (_from_buffer(_DOUBLES, y, False), _from_buffer(_DOUBLES, coupling, False),
                     _from_buffer(_DOUBLES, out, True))
        except ValueError:
            views = ()
        if views and len(views[0]) == 4 * n and len(views[1]) == n and len(views[2]) == size:
            return views
    return (_view(_DOUBLES, y, _F64, 4 * n, "y", False),
            _view(_DOUBLES, coupling, _F64, n, "coupling", False),
            _view(_DOUBLES, out, _F64, size, name, True))


_ND = np.ndarray
_twin_loop_rhs = lib.twin_loop_rhs


def loop_rhs(params: np.ndarray, t: float, y: np.ndarray, coupling: np.ndarray,
             f: np.ndarray) -> None:
    """dy/dt (4N) of the closed loop into f (``twin_loop_rhs``); y (4N), coupling (N) [N].

    The hottest call of the roll (thousands per simulated second), so the common case (numpy
    float64 arrays of the right sizes, the last params buffer) is checked in line; anything
    else goes through the checks that name the argument."""
    held = _loop_view
    if held[0] is not params:
        held = _loop(params)
    n = held[3]
    if (y.__class__ is _ND and y.dtype is _F64 and coupling.__class__ is _ND
            and coupling.dtype is _F64 and f.__class__ is _ND and f.dtype is _F64):
        try:
            yv = _from_buffer(_DOUBLES, y, False)
            cv = _from_buffer(_DOUBLES, coupling, False)
            fv = _from_buffer(_DOUBLES, f, True)
        except ValueError:
            pass
        else:
            if len(yv) == 4 * n and len(cv) == n and len(fv) == 4 * n:
                _twin_loop_rhs(held[1], t, yv, cv, fv)
                return
    _twin_loop_rhs(held[1], t, *_loop_views(y, coupling, f, n, 4 * n, "f"))


def loop_jacobian(params: np.ndarray, t: float, y: np.ndarray, coupling: np.ndarray,
                  J: np.ndarray) -> None:
    """d rhs / d y (4N x 4N) into J by grouped forward differences (``twin_loop_jacobian``)."""
    _, loop, _, n = _loop(params)
    lib.twin_loop_jacobian(loop, t, *_loop_views(y, coupling, J, n, 16 * n * n, "J"))


# --- the forward twin's pads (coulomb.h) -------------------------------------------------

_twin_return_map = lib.twin_return_map


def return_map(gain: np.ndarray, tangents: np.ndarray, normals: np.ndarray, A: np.ndarray,
               c: np.ndarray, f_b: np.ndarray, mu: float, sigma_c: np.ndarray,
               sigma_r: np.ndarray, tol_m: float, max_iter: int, sigma: np.ndarray,
               force: np.ndarray, slipping: np.ndarray, d_sigma: np.ndarray,
               converged: np.ndarray) -> None:
    """Coulomb's return map of M pads (``twin_return_map``; M from sigma_c (M, 2)): the pads'
    law (gain (M, 3, 2), tangents (M, 3, 2), normals (M, 3), A (M, 2, 2), c (M, 2)), the forces
    f_b (M, 3) at sigma_c, the last step's slip sigma_r (M, 2); writes sigma (M, 2), force
    (M, 3), slipping (M, int32), d_sigma (M, 2, 3) and converged (M, int32).

    A forward solve calls it about a thousand times with one law: the law's struct is kept,
    and the common case of the other arrays is checked in line."""
    M = sigma_c.size // 2
    held = _pad_laws
    if (len(held) == 8 and held[0] == M and held[1] is gain and held[2] is tangents
            and held[3] is normals and held[4] is A and held[5] is c):
        law = held[6]
    else:
        law = _pad_law(M, gain, tangents, normals, A, c)
    doubles_in, doubles_out, ints_out = (f_b, sigma_c, sigma_r), (sigma, force, d_sigma), \
        (slipping, converged)
    if (all(a.__class__ is _ND and a.dtype is _F64 for a in doubles_in + doubles_out)
            and all(a.__class__ is _ND and a.dtype is _INT for a in ints_out)):
        try:
            v = (_from_buffer(_DOUBLES, f_b, False), _from_buffer(_DOUBLES, sigma_c, False),
                 _from_buffer(_DOUBLES, sigma_r, False), _from_buffer(_DOUBLES, sigma, True),
                 _from_buffer(_DOUBLES, force, True), _from_buffer(_CINTS, slipping, True),
                 _from_buffer(_DOUBLES, d_sigma, True), _from_buffer(_CINTS, converged, True))
        except ValueError:
            v = ()
        if v and tuple(map(len, v)) == (3 * M, 2 * M, 2 * M, 2 * M, 3 * M, M, 6 * M, M):
            _twin_return_map(law, v[0], mu, v[1], v[2], tol_m, max_iter, *v[3:])
            return
    _twin_return_map(law, doubles(f_b, 3 * M, "f_b"), mu, doubles(sigma_c, 2 * M, "sigma_c"),
                     doubles(sigma_r, 2 * M, "sigma_r"), tol_m, max_iter,
                     writable(sigma, 2 * M, "sigma"), writable(force, 3 * M, "force"),
                     ints(slipping, M, "slipping", out=True),
                     writable(d_sigma, 6 * M, "d_sigma"),
                     ints(converged, M, "converged", out=True))


_pad_laws: tuple[Any, ...] = ()


def _pad_law(M: int, *arrays: np.ndarray) -> Any:
    """The ``twin_pad_law`` of M pads over (gain, tangents, normals, A, c); the last one's kept
    (a forward solve maps with one law many times), with the arrays it points into."""
    global _pad_laws
    held = _pad_laws
    if len(held) == 8 and held[0] == M and all(a is b for a, b in zip(held[1:6], arrays)):
        return held[6]
    names = ("gain", "tangents", "normals", "A", "c")
    sizes = (6 * M, 6 * M, 3 * M, 4 * M, 2 * M)
    views = [doubles(a, n, name) for a, n, name in zip(arrays, sizes, names)]
    law = ffi.new("twin_pad_law *", {"count": M, **dict(zip(names, views))})
    _pad_laws = (M, *arrays, law, views)
    return law
