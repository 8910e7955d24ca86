"""The compiled core (twin/native, twin._core through twin.core): portable C, no Python
needed, same answers; its one declaration is the public headers, read by cffi."""

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import twin
from twin import core
from twin.core import lib
from twin.feasibility import internal_force
from twin.initial import cone_start
from twin.solvers import native

NATIVE = Path(twin.__file__).parent / "native"
COMPILER = shutil.which("cc") or shutil.which("gcc")
needs_compiler = pytest.mark.skipif(COMPILER is None, reason="no C compiler on this machine")


def core_sources() -> list[Path]:
    """The C sources the FMU compiles too: everything but the FMI glue (no Python binding in C)."""
    return sorted(p for p in NATIVE.glob("*.c") if not p.name.startswith(("fmi", "fmu_")))


STRICT = ["-std=c99", "-O2", "-Wall", "-Wextra", "-pedantic", "-Werror"]


@needs_compiler
def test_core_compiles_warning_free_as_strict_c99(tmp_path):
    """-std=c99 -Wall -Wextra -pedantic -Werror accepts every core source without Python's
    headers: no C file of the core knows Python (cffi writes the binding at install)."""
    for source in core_sources():
        subprocess.run([COMPILER, *STRICT, "-c", str(source), "-o", str(tmp_path / "core.o")],
                       check=True, capture_output=True, text=True)


def test_no_hand_written_cpython_binding_is_left():
    """No C file parses Python arguments or holds Python buffers (the issue's grep)."""
    assert not [p.name for p in NATIVE.glob("*.c")
                if re.search(r"PyArg_|Py_buffer|Python\.h", p.read_text())]


def test_every_public_function_is_reachable_by_its_c_name():
    """The public headers are the whole interface: each function they declare is a function of
    twin.core.lib, under its own name (nothing renamed, nothing left out)."""
    build = NATIVE / "build_core.py"
    declared = set()
    for name in re.findall(r'"(\w+\.h)"', build.read_text().split("PUBLIC_HEADERS =")[1]
                           .split(")")[0]):
        text = re.sub(r"/\*.*?\*/", " ", (NATIVE / name).read_text(), flags=re.DOTALL)
        declared |= set(re.findall(r"\b(twin_\w+)\s*\(", text))
    assert len(declared) >= 35
    assert declared <= set(dir(lib)), sorted(declared - set(dir(lib)))


MAIN = r"""
#include <stdio.h>
#include <stdlib.h>
#include "twin_core.h"

/* in: count size | mu wp wi | blocks | w | x0;  out: status iterations | phi kkt | nu | x */
int main(int argc, char **argv)
{
    FILE *in = fopen(argv[1], "rb"), *out = fopen(argv[2], "wb");
    int dims[2], status[2];
    double consts[3], w[6], result[2], *blocks, *x;
    twin_fixture fx;
    twin_options options;
    twin_info info;
    twin_workspace *ws;
    long m;
    if (argc != 3 || in == NULL || out == NULL || fread(dims, sizeof(int), 2, in) != 2 ||
        fread(consts, sizeof(double), 3, in) != 3)
        return 2;
    m = (long)dims[0] * dims[1];
    blocks = malloc(sizeof(double) * 6 * m);
    x = malloc(sizeof(double) * m);
    if (fread(blocks, sizeof(double), 6 * m, in) != (size_t)(6 * m) ||
        fread(w, sizeof(double), 6, in) != 6 || fread(x, sizeof(double), m, in) != (size_t)m)
        return 2;
    fx.count = dims[0];
    fx.size = dims[1];
    fx.mu = consts[0];
    fx.wp = consts[1];
    fx.wi = consts[2];
    fx.blocks = blocks;
    ws = twin_workspace_new(fx.count, fx.size, 0);
    twin_default_options(&options);
    twin_newton(&fx, w, x, &options, &info, ws, NULL);
    status[0] = info.status;
    status[1] = info.iterations;
    result[0] = info.phi;
    result[1] = info.kkt;
    fwrite(status, sizeof(int), 2, out);
    fwrite(result, sizeof(double), 2, out);
    fwrite(info.nu, sizeof(double), 6, out);
    fwrite(x, sizeof(double), m, out);
    twin_workspace_free(ws);
    free(blocks);
    free(x);
    return fclose(out) != 0;
}
"""


@needs_compiler
def test_a_plain_c_program_solves_the_paper_example_like_the_python_api(paper, tmp_path):
    """The core linked with libm alone (no Python in the process) gives the Python API's optimum."""
    problem = paper.problem()
    main = tmp_path / "solve.c"
    main.write_text(MAIN)
    exe = tmp_path / "solve"
    subprocess.run([COMPILER, *STRICT, f"-I{NATIVE}", str(main), *map(str, core_sources()), "-lm",
                    "-o", str(exe)], check=True, capture_output=True, text=True)
    x0 = cone_start(problem).x
    data = (np.array([problem.count, problem.size], dtype=np.intc).tobytes()
            + np.array([problem.mu, problem.wp, problem.wi]).tobytes()
            + np.ascontiguousarray(problem.blocks).tobytes() + problem.wrench.tobytes()
            + x0.tobytes())
    (tmp_path / "in.bin").write_bytes(data)
    subprocess.run([str(exe), str(tmp_path / "in.bin"), str(tmp_path / "out.bin")], check=True,
                   env={})
    raw = (tmp_path / "out.bin").read_bytes()
    status, iterations = np.frombuffer(raw[:8], dtype=np.intc)
    values = np.frombuffer(raw[8:])
    phi, kkt, nu, x = values[0], values[1], values[2:8], values[8:].reshape(x0.shape)
    run = native.newton(problem, problem.wrench[None], x0[None])
    assert status == lib.TWIN_CONVERGED and iterations == run.iterations[0]
    assert phi == pytest.approx(run.phi[0], rel=1e-14)
    np.testing.assert_allclose(x, run.x[0], rtol=0, atol=1e-12 * np.abs(x).max())
    np.testing.assert_allclose(nu, run.nu[0], rtol=1e-10)
    assert kkt < 1e-11
    assert phi == pytest.approx(twin.solve(problem).objective, rel=1e-12)


def test_newton_reports_equilibrium_multipliers_and_a_trace(paper):
    """G x = w, grad phi = G^T nu (least squares), and the trace ends at the answer."""
    problem = paper.problem()
    x0 = cone_start(problem).x
    run = native.newton(problem, problem.wrench[None], x0[None], trace=True)
    x = run.x[0]
    assert run.converged[0] and native.STATUS[run.status[0]] == "converged"
    np.testing.assert_allclose(problem.wrench_of(x), problem.wrench, atol=1e-9)
    g, _ = native.gradient_hessian_case(x, problem.mu, problem.wp, problem.wi)
    np.testing.assert_allclose(problem.G.T @ run.nu[0], g.ravel(), atol=1e-9 * np.abs(g).max())
    assert len(run.trace_x) == run.iterations[0] == len(run.trace_step)
    np.testing.assert_array_equal(run.trace_x[-1], x)
    assert np.all((run.trace_step > 0) & (run.trace_step <= 1))
    assert 0 <= run.decrement[0] < 1e-12 * run.phi[0]


def test_a_start_outside_a_cone_is_refused(paper):
    """A start on or beyond a cone boundary returns not-interior and leaves x untouched."""
    problem = paper.problem()
    x0 = cone_start(problem).x.copy()
    x0[2, 1:] *= 10.0
    run = native.newton(problem, problem.wrench[None], x0[None])
    assert native.STATUS[run.status[0]] == "not-interior" and run.iterations[0] == 0
    np.testing.assert_array_equal(run.x[0], x0)


def numpy_closure_start(problem, wrenches, squeeze):
    """x_p + beta x_c in numpy: x_p by the SVD pseudo-inverse, beta from the quadratic's roots."""
    xp = (wrenches @ np.linalg.pinv(problem.G).T).reshape(len(wrenches), *squeeze.shape)
    mu, nc, tc = problem.mu, squeeze[:, 0], squeeze[:, 1:]
    n_p, t_p = xp[..., 0], xp[..., 1:]
    qa = (mu * nc) ** 2 - np.sum(tc * tc, axis=-1)
    qb = 2.0 * (mu * mu * n_p * nc - np.sum(t_p * tc, axis=-1))
    qc = (mu * n_p) ** 2 - np.sum(t_p * t_p, axis=-1)
    disc = qb * qb - 4.0 * qa * qc
    root = (-qb + np.sqrt(np.maximum(disc, 0.0))) / (2.0 * qa)
    crossing = np.maximum(np.where(disc < 0, -np.inf, root), -n_p / nc)
    beta = 2.0 * np.maximum(crossing.max(axis=-1), 0.0) + 1e-6 * np.abs(xp).max(axis=(1, 2))
    return xp + beta[:, None, None] * squeeze


@pytest.mark.parametrize("model", ["point", "soft"])
def test_closure_start_equals_the_numpy_closed_form(paper, model):
    """The C start x_p + beta x_c equals the same closed form in numpy (SVD pseudo-inverse)."""
    problem = paper.updated({"fixture.contact_model": model}).problem()
    squeeze = internal_force(problem)
    for scale in (1.0, 0.1, -2.0):
        W = problem.wrench[None] * np.array([[scale], [0.3 * scale]])
        x = native.closure_start(problem, W, squeeze)
        np.testing.assert_allclose(x, numpy_closure_start(problem, W, squeeze),
                                   atol=1e-11 * np.abs(x).max())
        np.testing.assert_allclose(problem.wrench_of(x), W, atol=1e-10 * np.abs(W).max())
        assert twin.objective.is_interior(x, problem.mu).all()


def test_closure_start_refuses_a_squeeze_outside_the_cones(paper):
    """A squeeze with a contact outside its cone is a ValueError, not a silent bad start."""
    problem = paper.problem()
    squeeze = internal_force(problem).copy()
    squeeze[0, 1] = 10.0 * squeeze[0, 0]
    with pytest.raises(ValueError, match="squeeze"):
        native.closure_start(problem, problem.wrench[None], squeeze)


def test_wrong_buffers_are_errors_naming_the_argument(paper):
    """Arrays handed to the core are checked before the call: a short, integer, strided or
    read-only array is a ValueError naming the argument, never a bad pointer."""
    problem = paper.problem()
    x = np.ones(problem.count * problem.size)
    with pytest.raises(ValueError, match="squeeze: expected 24 values"):
        native.closure_start(problem, problem.wrench[None], x[:-1])
    with pytest.raises(ValueError, match="blocks: expected a C-contiguous float64"):
        core.doubles(problem.blocks.astype(np.float32), None, "blocks")
    with pytest.raises(ValueError, match="x: expected a C-contiguous"):
        core.doubles(np.ones((4, 6))[:, ::2], 12, "x")
    frozen = np.ones(6)
    frozen.flags.writeable = False
    with pytest.raises(ValueError, match="f: the core writes this array"):
        core.writable(frozen, 6, "f")
    with pytest.raises(ValueError, match="contact: expected a C-contiguous int32"):
        core.ints(np.zeros(3, dtype=np.int64), 3, "contact")
    with pytest.raises(ValueError, match="size"):
        native.phi_case(np.ones((4, 2)), 0.4, 1.0, 1.0)


def test_the_hot_calls_check_their_arrays_too():
    """The return map's and the loop's in-line fast paths fall back to the checks that name
    the argument (a wrong dtype, a short or a read-only output), and compute the same."""
    from twin.forward.coulomb import PadLaw, return_map

    rng = np.random.default_rng(3)
    tangents = np.linalg.qr(rng.normal(size=(4, 3, 3)))[0]
    law = PadLaw.build(rng.normal(size=(4, 3, 2)) * 1e6, tangents[:, :, :2].copy(),
                       tangents[:, :, 2].copy())
    f_b, sigma_c = np.tile([1e3, 2e3, 5e3], (4, 1)), np.zeros((4, 2))
    args = (law.gain, law.tangents, law.normals, law.A, law.c, f_b, 0.4, sigma_c, sigma_c,
            1e-13, 30)

    def outs(**change):
        out = {"sigma": np.empty((4, 2)), "force": np.empty((4, 3)),
               "slipping": np.empty(4, np.intc), "d_sigma": np.empty((4, 2, 3)),
               "converged": np.empty(4, np.intc)}
        out.update(change)
        return out

    good = outs()
    core.return_map(*args, *good.values())
    np.testing.assert_array_equal(good["force"], return_map(f_b, law, 0.4, sigma_c)[1])
    with pytest.raises(ValueError, match="slipping: expected a C-contiguous int32"):
        core.return_map(*args, *outs(slipping=np.empty(4, np.int64)).values())
    with pytest.raises(ValueError, match="force: expected 12 values"):
        core.return_map(*args, *outs(force=np.empty((3, 3))).values())
    frozen = np.empty((4, 2))
    frozen.flags.writeable = False
    with pytest.raises(ValueError, match="sigma: the core writes this array"):
        core.return_map(*args, *outs(sigma=frozen).values())
