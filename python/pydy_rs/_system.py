"""A compiled system: SymPy matrices exported (``_dag``), compiled by pydy-rs (``_core``),
evaluated by its IR interpreter, or natively once ``backend="native"`` has built it."""

import threading
import weakref

import numpy as np
from sympy import Derivative, Matrix
from sympy.core.function import AppliedUndef
from sympy.physics.vector import dynamicsymbols

from . import _core
from ._dag import Dag


def _tuple(xs, what):
    if xs is None:
        return ()
    try:
        return tuple(xs)
    except TypeError:
        raise ValueError(f"{what} must be a sequence, got {type(xs).__name__}") from None


def _as_matrix(m, what):
    if m is None:
        return None
    if not hasattr(m, "shape") or len(m.shape) != 2:
        try:
            m = Matrix(m)
        except Exception:
            raise ValueError(f"{what} must be a SymPy Matrix, got {type(m).__name__}") from None
    return m


def _check_atoms(coordinates, speeds, specifieds, constants):
    seen = {}
    for role, atoms in (("coordinate", coordinates), ("speed", speeds),
                        ("specified", specifieds), ("constant", constants)):
        for a in atoms:
            if role == "constant":
                if not getattr(a, "is_Symbol", False):
                    raise ValueError(f"the constant {a!r} is not a SymPy Symbol")
            elif not isinstance(a, (AppliedUndef, Derivative)):
                raise ValueError(f"the {role} {a!r} is not a function of time such as q1(t)")
            if a in seen:
                raise ValueError(f"{a} is given twice (as a {seen[a]} and as a {role})")
            seen[a] = role


class CompiledSystem:
    """``M_full ẋ = F_full`` compiled by pydy-rs, with PyDy's argument conventions.

    ``rhs(x, t, p)`` (no specifieds) or ``rhs(x, t, r, p)``: ``p`` an array in the order of
    ``constants`` or a dict from constant to value; ``r`` an array in the order of
    ``specifieds``, a function ``r(x, t)`` returning one, or a dict whose keys are specifieds
    (or tuples of them) and whose values are floats, arrays or functions ``v(x, t)``.
    """

    def __init__(self, rhs, coordinates, speeds, constants=(), mass_matrix=None,
                 coordinate_derivatives=None, specifieds=None, backend="interpreted",
                 wait=True, cache_dir=None, _dag=None):
        self.coordinates = _tuple(coordinates, "coordinates")
        self.speeds = _tuple(speeds, "speeds")
        self.constants = _tuple(constants, "constants")
        self.specifieds = _tuple(specifieds, "specifieds")
        _check_atoms(self.coordinates, self.speeds, self.specifieds, self.constants)
        rhs = _as_matrix(rhs, "right_hand_side")
        mass = _as_matrix(mass_matrix, "mass_matrix")
        qdot = _as_matrix(coordinate_derivatives, "coordinate_derivatives")
        if rhs is None:
            raise ValueError("right_hand_side is required")
        if backend not in ("interpreted", "native"):
            raise ValueError(f"backend must be 'interpreted' or 'native', got {backend!r}")
        dag = Dag() if _dag is None else _dag
        entries = [dag.matrix(m) if m is not None else None for m in (rhs, mass, qdot)]
        atoms = self.coordinates + self.speeds + self.specifieds + self.constants
        index = {a: k for k, a in enumerate(atoms)}
        t = dynamicsymbols._t
        bindings = []
        for leaf, node in dag.leaves.items():
            k = len(atoms) if leaf == t else index.get(leaf)
            if k is not None:
                bindings.append((node, k))
        sizes = (len(self.coordinates), len(self.speeds), len(self.specifieds),
                 len(self.constants))
        flat = [None if e is None else (e[0], e[1][0], e[1][1]) for e in entries]
        self._build_args = (dag.kinds, dag.texts, dag.arity, dag.children, bindings, sizes,
                            flat[0], flat[1], flat[2])
        self._model = _core.build(*self._build_args)
        self.nq, self.nu, self.nr, self.np = sizes
        self.nx = self.nq + self.nu
        self.uses_time = self._model.uses_time()
        self._empty = np.zeros(0)
        self._native = None
        self._native_rhs = None
        self._native_error = None
        self._native_thread = None
        self._native_lock = threading.Lock()
        self._rhs_objects = weakref.WeakSet()  # the rhs functions to tell of the native build
        # The fast rhs (see _rhs_function) shadows the method, which documents it.
        self.rhs = self._rhs_function()
        self.backend = "interpreted"
        if backend == "native":
            self._start_native(cache_dir)
            if wait:
                self.wait_native()

    # ----- native backend ----------------------------------------------------------------

    def _start_native(self, cache_dir):
        from . import _native

        def work():
            try:
                # A model of its own: the interpreter's stays free for calls meanwhile.
                model = _core.build(*self._build_args)
                native = _native.load(model, cache_dir)
                with self._native_lock:
                    self._native = native
                    self._native_rhs = native.rhs
                    for rhs in self._rhs_objects:
                        rhs.set_native(native.rhs)
                self.backend = "native"
            except BaseException as e:  # reported by wait_native
                self._native_error = e

        self._native_thread = threading.Thread(target=work, daemon=True)
        self._native_thread.start()

    def wait_native(self):
        """Block until the native build (if one was started) is done; re-raise its error."""
        if self._native_thread is not None:
            self._native_thread.join()
        if self._native_error is not None:
            raise self._native_error
        return self._native is not None

    # ----- PyDy's argument conventions ---------------------------------------------------

    def _constants(self, p):
        if isinstance(p, dict):
            try:
                return np.array([p[c] for c in self.constants], dtype=float)
            except KeyError as e:
                raise ValueError(f"p: no value for the constant {e.args[0]}") from None
        return p

    def _specifieds(self, x, t, r, args=None):
        # PyDy calls r and the dict's functions with rhs's first two arguments as given:
        # r(t, x) with time_first.
        args = (x, t) if args is None else args
        if self.nr == 0:
            return self._empty
        if isinstance(r, dict):
            out = np.empty(self.nr)
            for k, v in r.items():
                keys = k if isinstance(k, tuple) else (k,)
                try:
                    idx = [self.specifieds.index(s) for s in keys]
                except ValueError:
                    raise ValueError(f"r: {k} is not a specified") from None
                out[idx] = v(*args) if callable(v) else v
            return out
        if callable(r):
            return r(*args)
        return r

    def _split(self, x, t, rp, args=None):
        if self.nr == 0:
            if len(rp) != 1:
                raise ValueError("rhs(x, t, p) takes p only: the system has no specifieds")
            return self._empty, self._constants(rp[0])
        if len(rp) != 2:
            raise ValueError("rhs(x, t, r, p) needs r and p: the system has specifieds")
        return self._specifieds(x, t, rp[0], args), self._constants(rp[1])

    def rhs(self, x, t, *rp):
        """``ẋ`` at ``rhs(x, t, p)`` or ``rhs(x, t, r, p)`` (see the class docs)."""
        return self._checked(x, t, rp)

    def _checked(self, x, t, rp, args=None):
        """``rhs`` for any arguments PyDy accepts: ``p`` a dict, ``r`` a function or a dict,
        sequences; a ``ValueError`` names what is wrong. ``args``: what functions in ``r``
        are called with (default ``(x, t)``)."""
        r, p = self._split(x, t, rp, args)
        if self._native_rhs is not None:
            return self._native_rhs(t, _f64(x), _vector(r), _f64(p))
        return self._model.rhs(x, t, _vector(r), p)

    def _rhs_function(self, time_first=False, doc=None):
        """PyDy's ``rhs(x, t, p)`` / ``rhs(x, t, r, p)`` (``t`` first if ``time_first``), a
        ``_core.Rhs``: numpy float64 arrays (``p`` not a dict, ``r`` not a function or a
        dict) go straight to the compiled rhs (the interpreter's or, once built, the native
        module's), with no Python code of ours on the way; anything else takes
        ``_checked``, which parses as PyDy does."""
        checked = self._checked
        if time_first:
            def checked(x, t, rp):
                return self._checked(x, t, rp, (t, x))
        rhs = _core.Rhs(self._model, checked, self.nr > 0, time_first)
        rhs.__doc__ = doc or CompiledSystem.rhs.__doc__
        with self._native_lock:
            if self._native_rhs is not None:
                rhs.set_native(self._native_rhs)
            self._rhs_objects.add(rhs)
        return rhs

    def _eval(self, name, x, t, rp, v=None):
        r, p = self._split(x, t, rp)
        return self._model.eval(name, x, float(t), r, p, v)

    def mass_matrix_full(self, x, *rp):
        """``M_full(x, p)`` (``nx × nx``); arguments as for ``rhs`` without ``t``."""
        return self._eval("mass_matrix_full", x, 0.0, rp)

    def forcing_full(self, x, t, *rp):
        """``F_full(x, t, r, p)`` (``nx``)."""
        return self._eval("forcing_full", x, t, rp)

    def jacobian_x(self, x, t, *rp):
        """``∂F_full/∂x`` (``nx × nx``), compiled on first use."""
        return self._eval("forcing_full_jacobian_x", x, t, rp)

    def jacobian_r(self, x, t, *rp):
        """``∂F_full/∂r`` (``nx × nr``), compiled on first use."""
        return self._eval("forcing_full_jacobian_r", x, t, rp)

    def mass_matrix_full_times_jacobian_x(self, x, v, *rp):
        """``∂(M_full(x) v)/∂x`` (``nx × nx``) at a vector ``v``, compiled on first use."""
        return self._eval("mass_matrix_full_times_jacobian_x", x, 0.0, rp, v)

    def rhs_batch(self, x, t, r, p):
        """``rhs`` over the rows of ``x`` (``(k, nx)``); ``t`` a float or ``(k,)``; ``r`` and
        ``p`` arrays ``(k, n)`` or one shared vector (arrays only: no dicts, no functions)."""
        x = np.ascontiguousarray(x, dtype=float)
        r = np.ascontiguousarray(np.zeros(0) if r is None else r, dtype=float)
        p = np.ascontiguousarray(self._constants(p), dtype=float)
        t = t if np.isscalar(t) else np.ascontiguousarray(t, dtype=float)
        return self._model.rhs_batch(x, t, r, p)

    def stats(self):
        """Operation counts of the compiled functions, per pass."""
        return self._model.stats()


def _vector(r):
    """A float (one specified) as PyDy takes it, or a sequence, as a 1-D float64 array."""
    return np.ascontiguousarray(r, dtype=float).reshape(-1)


def _f64(a):
    if type(a) is np.ndarray and a.dtype == np.float64:
        return a
    return np.ascontiguousarray(a, dtype=float)
