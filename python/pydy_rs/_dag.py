"""SymPy expressions as a DAG that keeps the sharing SymPy has in memory.

Every distinct Python object is exported once (memo by ``id``), children before parents, so
an expression that is a tree of 1.6 M operations but a DAG of a few thousand objects costs a
few thousand nodes. Structurally equal objects that are distinct in memory are merged on the
Rust side, where the expression core interns every node by its structure. Each node is a
kind (the SymPy class name, normalised for numbers and leaves), a text (a number, a name)
and the indices of its children. What the kinds mean, and which are refused, is decided in
one place: the reader in ``pydy_codegen::sympy_dag``.
"""

from sympy import Derivative, Rational, S
from sympy.core.function import AppliedUndef


class Dag:
    """The exported nodes: ``kinds``, ``texts``, ``arity`` and the flat ``children``;
    ``leaves`` maps every leaf expression (symbol, undefined function, derivative) to its
    node index."""

    def __init__(self):
        self.kinds = []
        self.texts = []
        self.arity = []
        self.children = []
        self.leaves = {}
        self._memo = {}
        self._keep = []

    def _new(self, kind, text, children):
        self.kinds.append(kind)
        self.texts.append(text)
        self.arity.append(len(children))
        self.children.extend(children)
        return len(self.kinds) - 1

    def _leaf(self, e, kind, text):
        i = self.leaves.get(e)
        if i is None:
            i = self._new(kind, text, ())
            self.leaves[e] = i
        return i

    def _atom(self, e):
        """The node of ``e`` if it has no children to export, else None."""
        if e.is_Number:
            if e.is_Integer:
                return self._new("Integer", str(e.p), ())
            if e.is_Rational:
                return self._new("Rational", "%d/%d" % (e.p, e.q), ())
            if e.is_Float:
                # The binary64 value lambdify computes with, as an exact fraction.
                r = Rational(float(e))
                return self._new("Float", "%d/%d" % (r.p, r.q), ())
            return self._new(type(e).__name__, str(e), ())
        if e.is_Symbol:
            return self._leaf(e, "Symbol", e.name)
        if isinstance(e, AppliedUndef):
            return self._leaf(e, "AppliedUndef", str(e))
        if isinstance(e, Derivative):
            return self._leaf(e, "Derivative", str(e))
        if e is S.Pi:
            return self._new("Pi", "", ())
        if e is S.Exp1:
            return self._new("Exp1", "", ())
        if not e.args:
            return self._new(type(e).__name__, str(e), ())
        return None

    def add(self, root):
        """The node index of ``root`` (exporting what is not exported yet)."""
        memo = self._memo
        got = memo.get(id(root))
        if got is not None:
            return got
        stack = [root]
        while stack:
            e = stack[-1]
            k = id(e)
            if k in memo:
                stack.pop()
                continue
            i = self._atom(e)
            if i is None:
                args = e.args
                pending = [a for a in args if id(a) not in memo]
                if pending:
                    stack.extend(pending)
                    continue
                i = self._new(type(e).__name__, "", [memo[id(a)] for a in args])
            memo[k] = i
            self._keep.append(e)
            stack.pop()
        return memo[id(root)]

    def matrix(self, m):
        """Node indices of a matrix's entries, row-major, and its shape."""
        rows, cols = m.shape
        return [self.add(m[i, j]) for i in range(rows) for j in range(cols)], (rows, cols)
