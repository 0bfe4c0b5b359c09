"""The pydy_rs package against PyDy itself (run by tests/pydy_bridge.rs in a venv).

Usage: bridge_check.py SPEC.json  -> prints a JSON report on stdout.

* SymPy's n_link_pendulum_on_cart(n), n = 1..10, through pydy_rs.generate_ode_function
  (full mass matrix form) against PyDy's lambdify generator on the same arguments, at random
  states, constants and inputs: worst norm-wise relative difference of the rhs.
* PyDy's other two forms (full rhs, minimal mass matrix with coordinate derivatives), p as a
  dict, r as an array, a function and a dict, time_first; PyDy's System with
  generator=pydy_rs.Generator against System with lambdify.
* pydy_rs.compile(KanesMethod) and compile(System): M_full, F_full, the three Jacobians
  against lambdified SymPy Jacobians, rhs_batch equal to rhs row by row, bit for bit.
* Errors: ValueError naming the problem for every class of bad input.
* backend="native" (if the spec asks): equal to the interpreter, then loaded from the cache
  with cargo unavailable.
* The Whipple bicycle as SymPy's test_kane3 builds it: rhs at the states of the spec.
"""

import json
import os
import sys
import textwrap
import time

import numpy as np
import sympy as sm
from pydy.codegen.ode_function_generators import generate_ode_function as pydy_generate
from pydy.system import System
from sympy.physics.mechanics import dynamicsymbols
from sympy.physics.mechanics.models import n_link_pendulum_on_cart

import pydy_rs

rng = np.random.default_rng(20261221)
report = {"timings": {}}


def rel(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


def pendulum(n):
    k = n_link_pendulum_on_cart(n, cart_force=True, joint_torques=False)
    t = dynamicsymbols._t
    consts = sorted((s for s in k.mass_matrix_full.free_symbols | k.forcing_full.free_symbols
                     if s != t), key=str)
    spec = [dynamicsymbols("F")]  # the cart force of n_link_pendulum_on_cart
    return k, consts, spec


def states(k, consts, nr):
    nx = len(k.q) + len(k.u)
    return (rng.uniform(-1, 1, nx), rng.uniform(-1, 1), rng.uniform(-1, 1, nr),
            rng.uniform(0.5, 1.5, len(consts)))


# ----- n-link pendulum on a cart, n = 1..10: pydy_rs vs lambdify ---------------------------
worst = {}
for n in range(1, 11):
    k, consts, spec = pendulum(n)
    args = (k.forcing_full, k.q, k.u, consts)
    kw = dict(mass_matrix=k.mass_matrix_full, specifieds=spec)
    t0 = time.perf_counter()
    ours = pydy_rs.generate_ode_function(*args, **kw)
    report["timings"][f"n{n}_pydy_rs"] = time.perf_counter() - t0
    ref = pydy_generate(*args, generator="lambdify", **kw)
    w = 0.0
    for _ in range(5):
        x, t, r, p = states(k, consts, len(spec))
        w = max(w, rel(ours(x, t, r, p), ref(x, t, r, p)))
    worst[n] = w
report["nlink_worst"] = worst

# ----- PyDy's three forms and argument conventions (n = 2) ---------------------------------
k, consts, spec = pendulum(2)
q, u = k.q, k.u
nq = len(q)
x, t, r, p = states(k, consts, len(spec))
pdict = dict(zip(consts, p))
kd = k.kindiffdict()
G = sm.Matrix([kd[qi.diff()] for qi in q])
forms = {
    "min_mass": ((k.forcing, q, u, consts), dict(mass_matrix=k.mass_matrix,
                                                 coordinate_derivatives=G, specifieds=spec)),
    "full_rhs": ((k.mass_matrix_full.LUsolve(k.forcing_full), q, u, consts),
                 dict(specifieds=spec)),
}
forms_worst = {}
for name, (a, kw) in forms.items():
    ours = pydy_rs.generate_ode_function(*a, **kw)
    ref = pydy_generate(*a, generator="lambdify", **kw)
    forms_worst[name] = rel(ours(x, t, r, p), ref(x, t, r, p))
# p as a dict, r as a function and as a dict, time first.
a, kw = forms["min_mass"]
ours = pydy_rs.generate_ode_function(*a, time_first=True, **kw)
ref = pydy_generate(*a, generator="lambdify", time_first=True, **kw)
rf = lambda x_, t_: np.array([0.3 * t_ + x_[0]])
rf_first = lambda t_, x_: rf(x_, t_)  # with time_first, PyDy calls r(t, x)
for label, rr in (("r_function", rf_first), ("r_dict", {spec[0]: rf_first}),
                  ("r_dict_float", {spec[0]: 0.25})):
    forms_worst[label] = rel(ours(t, x, rr, pdict), ref(t, x, rr, pdict))
# The fast path (numpy arrays) and the checked path (anything else PyDy takes) agree: x and
# p as lists, x of another dtype, r as a float (one specified), bit for bit.
ours = pydy_rs.generate_ode_function(k.forcing_full, q, u, consts,
                                     mass_matrix=k.mass_matrix_full, specifieds=spec)
fast = ours(x, t, r, p)
report["paths_bitwise"] = {
    "lists": bool(np.array_equal(ours(list(x), t, list(r), list(p)), fast)),
    "float_r": bool(np.array_equal(ours(x, t, float(r[0]), p), fast)),
    "int_x": bool(np.array_equal(ours(np.arange(len(x)) - 2, t, r, p),
                                 ours(np.arange(len(x)) - 2.0, t, r, p))),
    "p_dict": bool(np.array_equal(ours(x, t, r, pdict), fast)),
}
# The generator class through PyDy's own generate_ode_function.
ours = pydy_generate(*a, generator=pydy_rs.Generator, **kw)
forms_worst["pydy_generate_ode_function"] = rel(ours(x, t, r, p), ref(t, x, r, p))
# PyDy's System with generator=pydy_rs.Generator.
F = spec[0]
sys_ours = System(k, constants=pdict, specifieds={F: rf})
sys_ref = System(k, constants=pdict, specifieds={F: rf})
f_ours = sys_ours.generate_ode_function(generator=pydy_rs.Generator)
f_ref = sys_ref.generate_ode_function(generator="lambdify")
cs = sys_ours.constants_symbols
pd2 = {c: pdict[c] for c in cs}
forms_worst["system"] = rel(f_ours(x, t, {F: rf}, pd2), f_ref(x, t, {F: rf}, pd2))
sys_ours.times = np.linspace(0.0, 1.0, 11)
sys_ours.initial_conditions = dict(zip(list(q) + list(u), x))
sys_ref.times = sys_ours.times
sys_ref.initial_conditions = sys_ours.initial_conditions
forms_worst["system_integrate"] = rel(sys_ours.integrate(), sys_ref.integrate())
report["forms_worst"] = forms_worst

# ----- compile(KanesMethod): full forms, Jacobians, rhs_batch ------------------------------
cs = pydy_rs.compile(k)
report["compile_names"] = {"constants": [str(c) for c in cs.constants],
                           "specifieds": [str(s) for s in cs.specifieds]}
assert [str(c) for c in cs.constants] == [str(c) for c in consts], cs.constants
states_x = list(q) + list(u)
vsyms = sm.symbols(f"v0:{len(states_x)}")
Mv = k.mass_matrix_full * sm.Matrix(vsyms)
lam_in = (states_x, spec, consts, vsyms)
refs = {
    "mass_matrix_full": k.mass_matrix_full,
    "forcing_full": k.forcing_full,
    "jacobian_x": k.forcing_full.jacobian(states_x),
    "jacobian_r": k.forcing_full.jacobian(spec),
    "mass_matrix_full_times_jacobian_x": Mv.jacobian(states_x),
}
v = rng.uniform(-1, 1, len(states_x))
got = {
    "mass_matrix_full": cs.mass_matrix_full(x, r, p),
    "forcing_full": cs.forcing_full(x, t, r, p),
    "jacobian_x": cs.jacobian_x(x, t, r, p),
    "jacobian_r": cs.jacobian_r(x, t, r, p),
    "mass_matrix_full_times_jacobian_x": cs.mass_matrix_full_times_jacobian_x(x, v, r, p),
}
compile_worst = {}
for name, expr in refs.items():
    f = sm.lambdify(lam_in, expr, modules="numpy")
    want = np.asarray(f(x, r, p, v), dtype=float)
    compile_worst[name] = rel(got[name], want.reshape(got[name].shape))
compile_worst["rhs"] = rel(cs.rhs(x, t, r, p), pydy_generate(
    k.forcing_full, q, u, consts, mass_matrix=k.mass_matrix_full, specifieds=spec)(x, t, r, p))
# compile(System): the System's constants and specifieds, sorted by name (as consts here).
cs_sys = pydy_rs.compile(sys_ours)
assert list(cs_sys.constants) == list(consts) and list(cs_sys.specifieds) == spec
compile_worst["system"] = rel(cs_sys.rhs(x, t, r, p), cs.rhs(x, t, r, p))
X = rng.uniform(-1, 1, (7, len(states_x)))
R = rng.uniform(-1, 1, (7, 1))
batch = cs.rhs_batch(X, t, R, p)
report["batch_bitwise"] = all(
    np.array_equal(batch[i], cs.rhs(X[i], t, R[i], p)) for i in range(7))
report["compile_worst"] = compile_worst

# ----- errors ------------------------------------------------------------------------------
def error_of(f):
    try:
        f()
    except ValueError as e:
        return str(e)
    except Exception as e:  # the wrong exception type is a failure the Rust side reports
        return f"NOT A ValueError: {type(e).__name__}: {e}"
    return "NO ERROR"


kk = sm.Symbol("kk")
bad_rhs = k.forcing_full + sm.Matrix([kk] + [0] * (len(states_x) - 1))
errors = {
    "unknown_symbol": error_of(lambda: pydy_rs.generate_ode_function(
        bad_rhs, q, u, consts, mass_matrix=k.mass_matrix_full, specifieds=spec)),
    "non_square": error_of(lambda: pydy_rs.generate_ode_function(
        k.forcing_full, q, u, consts, mass_matrix=k.mass_matrix_full[:, :-1], specifieds=spec)),
    "mismatched_lengths": error_of(lambda: pydy_rs.generate_ode_function(
        k.forcing_full[:-1, :], q, u, consts, mass_matrix=k.mass_matrix_full, specifieds=spec)),
    "unknown_node": error_of(lambda: pydy_rs.generate_ode_function(
        k.forcing_full + sm.Matrix([sm.Abs(q[0])] + [0] * (len(states_x) - 1)), q, u, consts,
        mass_matrix=k.mass_matrix_full, specifieds=spec)),
    "specified_not_a_function": error_of(lambda: pydy_rs.generate_ode_function(
        k.forcing_full, q, u, consts, mass_matrix=k.mass_matrix_full, specifieds=[kk])),
    "bad_p_length": error_of(lambda: pydy_rs.generate_ode_function(
        k.forcing_full, q, u, consts, mass_matrix=k.mass_matrix_full, specifieds=spec)(
            x, t, r, p[:-1])),
    "compile_not_kane": error_of(lambda: pydy_rs.compile(42)),
}
report["errors"] = errors

# ----- backend="native" --------------------------------------------------------------------
spec_in = json.load(open(sys.argv[1]))
if spec_in.get("native_cache"):
    cache = spec_in["native_cache"]
    t0 = time.perf_counter()
    nat = pydy_rs.compile(k, backend="native", cache_dir=cache)
    report["timings"]["native_first"] = time.perf_counter() - t0
    report["native_backend"] = nat.backend
    report["native_worst"] = rel(nat.rhs(x, t, r, p), cs.rhs(x, t, r, p))
    # The cache: a second build of the same model must not run cargo.
    os.environ["CARGO"] = "/bin/false"
    t0 = time.perf_counter()
    again = pydy_rs.compile(k, backend="native", cache_dir=cache)
    report["timings"]["native_cached"] = time.perf_counter() - t0
    report["native_cached_worst"] = rel(again.rhs(x, t, r, p), cs.rhs(x, t, r, p))
    # The generator's rhs on the native backend (the same model, so the cache has it): its
    # fast path and its checked path (p a dict, r a function, x a list or of int dtype).
    gen_native = pydy_rs.generate_ode_function(
        k.forcing_full, q, u, consts, mass_matrix=k.mass_matrix_full, specifieds=spec,
        backend="native", cache_dir=cache)
    os.environ.pop("CARGO")
    ref = pydy_generate(k.forcing_full, q, u, consts, mass_matrix=k.mass_matrix_full,
                        specifieds=spec, generator="lambdify")
    xi = np.arange(len(x)) - 2
    report["native_generator_worst"] = max(
        rel(gen_native(x, t, r, p), ref(x, t, r, p)),
        rel(gen_native(x, t, rf, pdict), ref(x, t, rf, pdict)),
        rel(gen_native(list(x), t, list(r), list(p)), ref(x, t, r, p)),
        rel(gen_native(xi, t, r, p), ref(xi.astype(float), t, r, p)))

# ----- the Whipple bicycle of SymPy's test_kane3 -------------------------------------------
if spec_in.get("bicycle_states"):
    import sympy.physics.mechanics.tests.test_kane3 as tk
    src = open(tk.__file__).read()
    body = src.split("def test_bicycle():")[1].split("    # This is the start of entering")[0]
    ns = {}
    exec(src.split("@slow")[0], ns)
    t0 = time.perf_counter()
    exec(textwrap.dedent(body), ns)
    KM = ns["KM"]
    t1 = time.perf_counter()
    bike = pydy_rs.compile(KM)
    t2 = time.perf_counter()
    report["timings"]["bicycle_kane"] = t1 - t0
    report["timings"]["bicycle_compile"] = t2 - t1
    names = [str(c) for c in bike.constants]
    report["bicycle"] = {
        "coordinates": [str(s) for s in bike.coordinates],
        "speeds": [str(s) for s in bike.speeds],
        "constants": names,
        "specifieds": [str(s) for s in bike.specifieds],
        "rhs": [],
    }
    pvals = spec_in["bicycle_parameters"]
    pb = np.array([pvals[nm] for nm in names])
    for xs in spec_in["bicycle_states"]:
        args = (np.array(xs), 0.0) + (() if bike.nr == 0 else (np.zeros(bike.nr),)) + (pb,)
        report["bicycle"]["rhs"].append(list(map(float, bike.rhs(*args))))

print(json.dumps(report))
