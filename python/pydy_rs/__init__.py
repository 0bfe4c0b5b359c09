"""pydy-rs as a code generator for PyDy.

* ``generate_ode_function(...)``: PyDy's function, signature and meaning, compiled by pydy-rs;
* ``Generator``: an ``ODEFunctionGenerator`` for ``generate_ode_function(...,
  generator=pydy_rs.Generator)`` and ``System.generate_ode_function(generator=...)``;
* ``compile(kane_or_system)``: a ``CompiledSystem`` from a ``KanesMethod`` or a PyDy
  ``System`` (``M_full``, ``F_full``), with the Jacobians and ``rhs_batch``.

``backend="interpreted"`` (the default) evaluates with pydy-rs's IR interpreter at once;
``backend="native"`` builds the generated crate with cargo (cached by content hash).
"""

from ._system import CompiledSystem
from ._ode import Generator, generate_ode_function, compile

__all__ = ["CompiledSystem", "Generator", "generate_ode_function", "compile"]
