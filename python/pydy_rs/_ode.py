"""PyDy's ``generate_ode_function`` and a generator class over pydy-rs."""

from collections.abc import Sequence

import numpy as np
from pydy.codegen import ode_function_generators as _pydy
from sympy.core.function import AppliedUndef
from sympy.physics.vector import dynamicsymbols

from ._dag import Dag
from ._system import CompiledSystem


def _sequence(xs):
    # As PyDy does: a set keeps its (per-process) iteration order as a tuple.
    if xs is not None and not isinstance(xs, Sequence):
        return tuple(xs)
    return xs


class Generator(_pydy.ODEFunctionGenerator):
    """An ``ODEFunctionGenerator`` whose numerics are pydy-rs's: PyDy's three forms
    (``ẋ = F``; ``M_full ẋ = F``; ``M u̇ = F, q̇ = G``) are compiled as ``M_full ẋ = F_full``
    and solved inside the compiled ``rhs`` (the ``linear_sys_solver`` is not used). The rhs it
    generates (``CompiledSystem._rhs_function``) takes what PyDy documents: ``p`` an array or
    a dict, ``r`` an array, a function or a dict, ``time_first``; numpy float64 arrays go
    straight to the compiled rhs, anything else is parsed as PyDy parses it
    (``constants_arg_type`` and ``specifieds_arg_type`` are accepted; the type of each
    argument is recognized on every call, as PyDy does without them). Extra keyword
    arguments: ``backend`` (``"interpreted"`` or ``"native"``), ``cache_dir`` (native
    builds), ``wait`` (``False``: return at once, with the interpreter until the native build
    is done); ``force_c_contiguous`` is accepted and ignored (any strides work).

    Inconsistent input raises ``ValueError`` naming the problem: a symbol that is none of the
    coordinates, speeds, constants or specifieds, a non-square mass matrix, mismatched
    lengths, an unsupported SymPy node type.
    """

    def __init__(self, right_hand_side, coordinates, speeds, constants=(), mass_matrix=None,
                 coordinate_derivatives=None, specifieds=None, linear_sys_solver="numpy",
                 constants_arg_type=None, specifieds_arg_type=None, time_first=False,
                 backend="interpreted", cache_dir=None, wait=True, force_c_contiguous=None):
        constants = _sequence(constants)
        specifieds = _sequence(specifieds)
        self.system = CompiledSystem(
            right_hand_side, coordinates, speeds, constants, mass_matrix=mass_matrix,
            coordinate_derivatives=coordinate_derivatives, specifieds=specifieds,
            backend=backend, wait=wait, cache_dir=cache_dir)
        self._t = 0.0
        super().__init__(right_hand_side, coordinates, speeds, constants,
                         mass_matrix=mass_matrix,
                         coordinate_derivatives=coordinate_derivatives,
                         specifieds=specifieds, linear_sys_solver=linear_sys_solver,
                         constants_arg_type=constants_arg_type,
                         specifieds_arg_type=specifieds_arg_type, time_first=time_first)

    def _eval_arrays(self, kinds):
        s = self.system

        def ev(q, u, *rp):
            x = np.concatenate((q, u))
            r, p = (s._empty, rp[0]) if len(rp) == 1 else rp
            out = tuple(s._model.eval(k, x, float(self._t), r, p) for k in kinds)
            if kinds[-1] == "forcing_full" and len(kinds) == 3:
                # The minimal form: (M, F, G) with G the first nq rows of F_full.
                out = (out[0], out[1], out[2][: s.nq])
            return out[0] if len(out) == 1 else out

        return ev

    def generate_full_rhs_function(self):
        self.define_inputs()
        self.eval_arrays = self._eval_arrays(["rhs"])

    def generate_full_mass_matrix_function(self):
        self.define_inputs()
        self.eval_arrays = self._eval_arrays(["mass_matrix_full", "forcing_full"])

    def generate_min_mass_matrix_function(self):
        self.define_inputs()
        self.eval_arrays = self._eval_arrays(["mass_matrix", "forcing", "forcing_full"])

    def _create_base_rhs_function(self):
        # PyDy's base rhs (q, u, [r,] p) is not used: the rhs below calls the compiled rhs
        # with the state as it was given.
        self._base_rhs = None

    def _create_rhs_function(self):
        return self.system._rhs_function(self.time_first, self._generate_rhs_docstring())


def generate_ode_function(*args, **kwargs):
    """PyDy's ``generate_ode_function`` (same signature, same meaning, same returned rhs) with
    ``generator=pydy_rs.Generator`` as the default; any other generator is PyDy's."""
    generator = kwargs.pop("generator", Generator)
    if generator is Generator or (isinstance(generator, type) and issubclass(generator, Generator)):
        return generator(*args, **kwargs).generate()
    return _pydy.generate_ode_function(*args, generator=generator, **kwargs)


def compile(kane_or_system, backend="interpreted", wait=True, cache_dir=None):
    """A ``CompiledSystem`` of ``M_full ẋ = F_full`` from a ``KanesMethod`` or a PyDy
    ``System``. A System gives its constants and specifieds (sorted by name); from a
    ``KanesMethod`` they are the symbols and the functions of time other than ``q`` and ``u``
    found in ``M_full`` and ``F_full`` (sorted by name). The ``CompiledSystem`` lists them in
    ``constants`` and ``specifieds``: the order of ``p`` and ``r`` as arrays."""
    km = getattr(kane_or_system, "eom_method", None)
    if km is None:
        km = kane_or_system
    if not hasattr(km, "mass_matrix_full") or not hasattr(km, "q"):
        raise ValueError(
            f"compile takes a KanesMethod or a pydy System, got {type(kane_or_system).__name__}")
    try:
        mass, forcing = km.mass_matrix_full, km.forcing_full
    except (AttributeError, ValueError) as e:
        raise ValueError(f"the equations of motion are not formed yet ({e})") from None
    q, u = list(km.q), list(km.u)
    dag = Dag()
    dag.matrix(forcing)
    dag.matrix(mass)
    if km is not kane_or_system:
        constants = sorted(kane_or_system.constants_symbols, key=str)
        specifieds = sorted(kane_or_system.specifieds_symbols, key=str)
    else:
        t = dynamicsymbols._t
        states = set(q) | set(u)
        constants = sorted((s for s in dag.leaves if s.is_Symbol and s != t), key=str)
        specifieds = sorted((s for s in dag.leaves
                             if isinstance(s, AppliedUndef) and s not in states), key=str)
    return CompiledSystem(forcing, q, u, constants, mass_matrix=mass,
                          specifieds=specifieds or None, backend=backend, wait=wait,
                          cache_dir=cache_dir, _dag=dag)
