"""Forward-mode dual numbers over LLVM IR values: the exact Jacobian of the compiled
equations from the same law formulas.

A :class:`Dual` holds a value and its partial derivatives with respect to the
state [q, q'] (direction k < n_dof is q_k, k >= n_dof is q'_(k − n_dof)), each an
IR value (:class:`railmbs.engines.ir._Value`) or a plain number. Only the
directions a quantity structurally depends on are kept (a sparse dict), so a
link's force carries the 2 to 24 partials of the coordinates of its two objects,
not 2·n_dof. Arithmetic on duals emits the value's instructions exactly as the
plain equations emit them, and the derivatives' instructions beside them, with
plain zeros and ones folded away.

:data:`DUAL_OPS` is the ops namespace of :mod:`railmbs.model.laws`
(``abs, sqrt, tanh, atan, exp, minimum, maximum, step, square``) on duals, so every law's
``_evaluate``, the creepages (:func:`railmbs.engines.equations.creepages`) and the
kinematics of :func:`railmbs.engines.compiled._chunks` run unchanged over it. The
derivative of a kink (``minimum``, ``maximum``, ``abs``) is the one of the branch
the value takes (the one-sided derivative ``select`` picks), and ``step`` has
derivative zero: the Jacobian of the piecewise-smooth laws where they are smooth.
"""

from __future__ import annotations

import math
from typing import Any

from railmbs.engines.ir import IR_OPS, _Function, _Value, table_lookup

Partials = dict[int, Any]


def _is(x: Any, c: float) -> bool:
    return not isinstance(x, _Value) and x == c


def _times(a: Any, b: Any) -> Any:
    """a·b with plain zeros and ones folded (for derivatives only)."""
    if _is(a, 0.0) or _is(b, 0.0):
        return 0.0
    if _is(a, 1.0):
        return b
    if _is(b, 1.0):
        return a
    if _is(a, -1.0):
        return -b
    if _is(b, -1.0):
        return -a
    return a * b


def _plus(a: Any, b: Any) -> Any:
    """a + b with plain zeros folded (for derivatives only)."""
    if _is(a, 0.0):
        return b
    if _is(b, 0.0):
        return a
    return a + b


def _combine(ca: Any, da: Partials, cb: Any, db: Partials) -> Partials:
    """ca·da + cb·db direction by direction."""
    out: Partials = {}
    for k in da.keys() | db.keys():
        v = _plus(_times(ca, da[k]) if k in da else 0.0, _times(cb, db[k]) if k in db else 0.0)
        if not _is(v, 0.0):
            out[k] = v
    return out


def _scale(c: Any, d: Partials) -> Partials:
    return {k: v for k, v in ((k, _times(c, x)) for k, x in d.items()) if not _is(v, 0.0)}


def _parts(x: Any) -> tuple[Any, Partials]:
    return (x.v, x.d) if isinstance(x, Dual) else (x, {})


class Dual:
    """A value and its partial derivatives by state direction.

    Parameters
    ----------
    v : IR value or float
        The value.
    d : dict of int to IR value or float
        ∂v/∂x_k for the directions k it depends on.
    """

    __slots__ = ("d", "v")

    def __init__(self, v: Any, d: Partials | None = None) -> None:
        self.v = v
        self.d = d or {}

    def __add__(self, o: Any) -> Dual:
        ov, od = _parts(o)
        return Dual(self.v + ov, _combine(1.0, self.d, 1.0, od))

    def __radd__(self, o: Any) -> Dual:
        ov, od = _parts(o)
        return Dual(ov + self.v, _combine(1.0, od, 1.0, self.d))

    def __sub__(self, o: Any) -> Dual:
        ov, od = _parts(o)
        return Dual(self.v - ov, _combine(1.0, self.d, -1.0, od))

    def __rsub__(self, o: Any) -> Dual:
        ov, od = _parts(o)
        return Dual(ov - self.v, _combine(1.0, od, -1.0, self.d))

    def __mul__(self, o: Any) -> Dual:
        ov, od = _parts(o)
        return Dual(self.v * ov, _combine(ov, self.d, self.v, od))

    def __rmul__(self, o: Any) -> Dual:
        ov, od = _parts(o)
        return Dual(ov * self.v, _combine(self.v, od, ov, self.d))

    def __truediv__(self, o: Any) -> Dual:
        ov, od = _parts(o)
        v = self.v / ov
        inverse = 1.0 / ov
        if not od:
            return Dual(v, _scale(inverse, self.d))
        # (a/b)' = (a' − v·b') / b
        return Dual(v, _combine(inverse, self.d, -(v * inverse), od))

    def __rtruediv__(self, o: Any) -> Dual:
        ov, od = _parts(o)
        v = ov / self.v
        inverse = 1.0 / self.v
        return Dual(v, _combine(inverse, od, -(v * inverse), self.d))

    def __neg__(self) -> Dual:
        return Dual(-self.v, _scale(-1.0, self.d))


def _function(*xs: Any) -> _Function | None:
    for x in xs:
        for y in ((x.v, *x.d.values()) if isinstance(x, Dual) else (x,)):
            if isinstance(y, _Value):
                return y.fn
    return None


def _select(fn: _Function, predicate: str, a: Any, b: Any, x: Any, y: Any) -> Dual:
    """x where ``a predicate b`` holds, else y (values and each derivative)."""
    xv, xd = _parts(x)
    yv, yd = _parts(y)
    c = fn.value(f"fcmp {predicate} double {fn.ref(a)}, {fn.ref(b)}")

    def pick(p: Any, q: Any) -> Any:
        if not isinstance(p, _Value) and not isinstance(q, _Value) and p == q:
            return p
        return fn.value(f"select i1 {c.name}, double {fn.ref(p)}, double {fn.ref(q)}")

    d = {k: pick(xd.get(k, 0.0), yd.get(k, 0.0)) for k in xd.keys() | yd.keys()}
    return Dual(pick(xv, yv), d)


class DualOps:
    """The elementary functions of :mod:`railmbs.model.laws` on :class:`Dual` numbers
    (on other values they are :data:`railmbs.engines.ir.IR_OPS`)."""

    @staticmethod
    def abs(x: Any) -> Any:
        if not isinstance(x, Dual):
            return IR_OPS.abs(x)
        fn = _function(x)
        if fn is None:
            return Dual(abs(x.v), {k: math.copysign(1.0, x.v) * v for k, v in x.d.items()})
        sign = fn.select("oge", x.v, 0.0, 1.0, -1.0)
        return Dual(IR_OPS.abs(x.v), _scale(sign, x.d))

    @staticmethod
    def sqrt(x: Any) -> Any:
        if not isinstance(x, Dual):
            return IR_OPS.sqrt(x)
        v = IR_OPS.sqrt(x.v)
        # 0.5/v is ∞ at x = 0, and ∞·0 is NaN where x's derivatives are 0 there (the
        # approach max(δ, 0) of a patch that does not touch): the floor makes that 0
        return Dual(v, _scale(0.5 / IR_OPS.maximum(v, 1e-150), x.d) if x.d else {})

    @staticmethod
    def tanh(x: Any) -> Any:
        if not isinstance(x, Dual):
            return IR_OPS.tanh(x)
        v = IR_OPS.tanh(x.v)
        return Dual(v, _scale(1.0 - v * v, x.d) if x.d else {})

    @staticmethod
    def atan(x: Any) -> Any:
        if not isinstance(x, Dual):
            return IR_OPS.atan(x)
        v = IR_OPS.atan(x.v)
        return Dual(v, _scale(1.0 / (1.0 + x.v * x.v), x.d) if x.d else {})

    @staticmethod
    def exp(x: Any) -> Any:
        if not isinstance(x, Dual):
            return IR_OPS.exp(x)
        v = IR_OPS.exp(x.v)
        return Dual(v, _scale(v, x.d) if x.d else {})

    @staticmethod
    def minimum(a: Any, b: Any) -> Any:
        if isinstance(b, float) and b == math.inf:
            return a
        fn = _function(a, b)
        if fn is None:
            return IR_OPS.minimum(_parts(a)[0], _parts(b)[0])
        return _select(fn, "olt", _parts(b)[0], _parts(a)[0], b, a)

    @staticmethod
    def maximum(a: Any, b: Any) -> Any:
        if isinstance(b, float) and b == -math.inf:
            return a
        fn = _function(a, b)
        if fn is None:
            return IR_OPS.maximum(_parts(a)[0], _parts(b)[0])
        return _select(fn, "ogt", _parts(b)[0], _parts(a)[0], b, a)

    @staticmethod
    def step(x: Any) -> Any:
        return IR_OPS.step(_parts(x)[0])

    @staticmethod
    def square(x: Any) -> Any:
        return x * x

    @staticmethod
    def table(x: Any, column: Any) -> Any:
        """A table's lookup (:mod:`railmbs.model.tables`); its derivative is the
        piecewise-constant slope."""
        if not isinstance(x, Dual):
            return IR_OPS.table(x, column)
        fn = _function(x)
        if fn is None:
            return Dual(IR_OPS.table(x.v, column), {})
        v, slope = table_lookup(fn, x.v, column)
        return Dual(v, _scale(slope, x.d) if x.d else {})


DUAL_OPS = DualOps()


def value(x: Any) -> Any:
    """The value of a dual (or x itself)."""
    return x.v if isinstance(x, Dual) else x


def partials(x: Any) -> Partials:
    """The partial derivatives of a dual (empty for anything else)."""
    return x.d if isinstance(x, Dual) else {}
