#!/usr/bin/env python3
"""pydy_rs (python/) against PyDy's own generators, one run, side by side.

Usage: pydy_rs_bench.py [--links 5,10,20] [--bicycle] [--cython-timeout 1800] [--reps 3]
                        [--build-reps 1] [--cache DIR]
Needs the pydy_rs package (pip install ./python), sympy, pydy, numpy, scipy, cython and
cargo. Prints one JSON object per measurement and a table of medians:

* to_callable: wall time from a formed KanesMethod (M_full, F_full) to a callable rhs:
  pydy_rs interpreted (export + read + compile), pydy_rs native (the same + writing and
  building the generated crate with cargo; pyo3/numpy already compiled in the shared cache
  target by a warm-up model, the model itself never built before), PyDy's cython generator,
  PyDy's lambdify generator (cse=True). Each in a child process (a fresh interpreter, so
  SymPy's caches do not carry over, and cython can be stopped at --cython-timeout).
  --build-reps processes each (default 1: SymPy's derivation of n = 20 alone takes minutes).
* per_call: the rhs(x, t, r, p) each returns, at one random state, median over --reps
  repetitions of a timeit loop: PyDy's generators through PyDy's argument parsing,
  pydy_rs's through its own (the same meaning, with a fast path for numpy arrays); and the
  floor of a call, a pyo3 function taking the same arguments and returning a new array.
  The two sides of each target (interpreted vs native, native vs cython; and native vs
  lambdify) are also timed in one process, their loops alternating ("same process"), which
  keeps the ratio honest on a loaded machine.
Models: SymPy's n_link_pendulum_on_cart(n, cart_force=True) and, with --bicycle, the Whipple
bicycle as sympy/physics/mechanics/tests/test_kane3.py builds it (unsimplified).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
import timeit


def kane(model):
    """A formed KanesMethod, its constants and its specifieds."""
    import sympy as sm
    from sympy.physics.mechanics import dynamicsymbols

    if model == "bicycle":
        import sympy.physics.mechanics.tests.test_kane3 as tk
        src = open(tk.__file__).read()
        body = src.split("def test_bicycle():")[1].split("    # This is the start of entering")[0]
        ns = {}
        exec(src.split("@slow")[0], ns)
        exec(textwrap.dedent(body), ns)
        k, spec = ns["KM"], []
    else:
        from sympy.physics.mechanics.models import n_link_pendulum_on_cart
        k = n_link_pendulum_on_cart(int(model), cart_force=True, joint_torques=False)
        spec = [dynamicsymbols("F")]
    t = dynamicsymbols._t
    M, F = k.mass_matrix_full, k.forcing_full
    consts = sorted((s for s in M.free_symbols | F.free_symbols if s != t and s.is_Symbol),
                    key=str)
    return k, M, F, consts, spec


def child(model, how, reps, cache):
    """One measurement in this process: prints {"to_callable_s", "per_call_s"} and, for
    pydy_rs native, cython and lambdify, "vs": the per-call time of the generator they are
    compared with (interpreted, native, native), measured here interleaved with their own."""
    import numpy as np
    import pydy.codegen.ode_function_generators  # noqa: F401  (imported before the clock)
    import pydy_rs  # noqa: F401

    k, M, F, consts, spec = kane(model)
    t0 = time.perf_counter()
    rhs = generate(k, M, F, consts, spec, how, cache)
    build = time.perf_counter() - t0
    rng = np.random.default_rng(1)
    nx = len(k.q) + len(k.u)
    x, p = rng.uniform(-0.3, 0.3, nx), rng.uniform(0.5, 1.5, len(consts))
    r = np.zeros(len(spec))
    calls = {how: rhs}
    # The other side of each target's ratio, in this process (the native module from the
    # cache the native child has just filled: no build).
    other = {"pydy_rs_native": "pydy_rs", "cython": "pydy_rs_native",
             "lambdify": "pydy_rs_native"}.get(how)
    if other:
        calls[other] = generate(k, M, F, consts, spec, other, cache)
    if how == "pydy_rs":
        # The floor: a pyo3 function taking the same arguments, returning a new array.
        from pydy_rs import _core
        calls["floor"] = lambda x_, t_, *rp: _core.call_floor(x_, t_, r, p)
    times = per_calls({name: (lambda f=f: f(x, 0.0, r, p)) if spec else
                       (lambda f=f: f(x, 0.0, p)) for name, f in calls.items()}, reps)
    out = {"to_callable_s": build, "per_call_s": times[how]}
    if other:
        out["vs"] = {other: times[other]}
    if "floor" in times:
        out["floor_s"] = times["floor"]
    print(json.dumps(out))


def generate(k, M, F, consts, spec, how, cache):
    """The rhs of generator `how` for the formed KanesMethod."""
    from pydy.codegen.ode_function_generators import generate_ode_function as pydy_gen
    # Lists: PyDy adds coordinates + speeds, which for Matrix q, u of different lengths fails.
    args = (F, list(k.q), list(k.u), consts)
    kw = dict(mass_matrix=M, specifieds=spec or None)
    if how.startswith("pydy_rs"):
        import pydy_rs
        backend = "native" if how == "pydy_rs_native" else "interpreted"
        return pydy_rs.generate_ode_function(*args, backend=backend, cache_dir=cache, **kw)
    return pydy_gen(*args, generator=how, **kw)


def per_calls(calls, reps):
    """For each named call, the median over `reps` timeit loops (of about 0.2 s each) of
    one call; the loops of the different calls alternate, so load changes hit all alike."""
    numbers = {}
    for name, call in calls.items():
        call()
        numbers[name] = max(1, int(0.2 / max(1e-7, timeit.timeit(call, number=3) / 3)))
    per = {name: [] for name in calls}
    for _ in range(reps):
        for name, call in calls.items():
            per[name].append(timeit.timeit(call, number=numbers[name]) / numbers[name])
    return {name: statistics.median(v) for name, v in per.items()}


def run(model, how, reps, cache, timeout):
    cmd = [sys.executable, __file__, "--child", model, how, str(reps), cache]
    t0 = time.perf_counter()
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"error": f"more than {timeout} s"}
    if out.returncode != 0:
        return {"error": out.stderr.strip().splitlines()[-1] if out.stderr.strip() else "failed"}
    r = json.loads(out.stdout.strip().splitlines()[-1])
    r["wall_s"] = time.perf_counter() - t0
    return r


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        model, how, reps, cache = sys.argv[2:6]
        return child(model, how, int(reps), cache)
    ap = argparse.ArgumentParser()
    ap.add_argument("--links", default="5,10,20")
    ap.add_argument("--bicycle", action="store_true")
    ap.add_argument("--cython-timeout", type=float, default=1800)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--build-reps", type=int, default=1)
    ap.add_argument("--cache", help="native cache directory to reuse (default: a fresh one)")
    a = ap.parse_args()
    models = [m for m in a.links.split(",") if m] + (["bicycle"] if a.bicycle else [])
    cache = a.cache or tempfile.mkdtemp(prefix="pydy_rs_bench_")
    # Warm-up: pyo3 and numpy compiled once into the cache's shared target.
    warm = run("1", "pydy_rs_native", 1, cache, 3600)
    print(json.dumps({"warm_up_native_n1": warm}), flush=True)
    hows = ["pydy_rs", "pydy_rs_native", "cython", "lambdify"]
    rows = []
    for model in models:
        for how in hows:
            timeout = a.cython_timeout if how == "cython" else 3600
            # to_callable: the median of --build-reps fresh processes for the cheap ones;
            # one run for cython and native (a second native run would hit the cache).
            n = 1 if how in ("cython", "pydy_rs_native") else a.build_reps
            res = [run(model, how, a.reps, cache, timeout) for _ in range(n)]
            ok = [r for r in res if "error" not in r]
            row = {"model": model, "how": how}
            if ok:
                for key in ("to_callable_s", "per_call_s", "floor_s"):
                    if key in ok[0]:
                        row[key] = statistics.median(r[key] for r in ok)
                if "vs" in ok[0]:
                    row["vs"] = {o: statistics.median(r["vs"][o] for r in ok)
                                 for o in ok[0]["vs"]}
            else:
                row["error"] = res[0]["error"]
            print(json.dumps(row), flush=True)
            rows.append(row)
    print("\nmodel     generator        to callable    rhs per call")
    for r in rows:
        if "error" in r:
            print(f"{r['model']:<9} {r['how']:<16} {r['error']}")
        else:
            print(f"{r['model']:<9} {r['how']:<16} {r['to_callable_s']:10.3f} s  "
                  f"{r['per_call_s'] * 1e6:10.2f} us")
            if "floor_s" in r:
                print(f"{r['model']:<9} {'(call floor)':<16} {'':12}  "
                      f"{r['floor_s'] * 1e6:10.2f} us")
            for other, t in r.get("vs", {}).items():
                print(f"{r['model']:<9}   same process: {other} {t * 1e6:.2f} us, "
                      f"{other} / {r['how']} = {t / r['per_call_s']:.3f}")


if __name__ == "__main__":
    main()
