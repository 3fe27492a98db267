"""The small condition language in which the panel rules are declared.

A rule's condition is a conjunction of *atoms*: a comparison of the velocity
``V`` or the projectile mass ``MP`` with a threshold ``T.<name>`` (a
quantity computed by :class:`~dustmap.model.panels.PanelInputs`, e.g.
``T.v_s2``) or a parameter ``P.<name>`` (e.g. ``P.v_frag``), or a boolean
``Flag`` computed by ``PanelInputs`` (the Exp 18 polygon).  For example::

    S2 = (V <= T.v_s2) & (V < T.v_cent)        # Eqs. S2_threshold, centrifugal

The rule tables are written once, as data (:mod:`dustmap.model.panels`), and
every path reads them: the vectorized classification (all conditions as
arrays), the scalar path (first rule that holds, with early exit, so only the
thresholds it reaches are computed), :class:`dustmap.Pairs` (every velocity
atom is a breakpoint of a prepared pair) and the optional compiled kernel
(:mod:`dustmap.model.kernel`, generated from the same atoms).

Each condition compiles itself into two Python functions of a
``PanelInputs``-like object ``c``: :meth:`Cond.array` (``&`` of the atoms:
numpy arrays, but also correct for floats) and :meth:`Cond.scalar` (``and``,
short-circuit, for floats).
"""

from __future__ import annotations

__all__ = ["Ref", "V", "MP", "T", "P", "Cmp", "Flag", "Cond", "ALWAYS", "NEGATED", "STRICT", "GUARD", "Undecided", "CODE_GLOBALS"]

#: Comparison operators and their negation (inputs are never NaN).
NEGATED = {"<": ">=", "<=": ">", ">": "<=", ">=": "<"}
#: Which operators exclude equality.
STRICT = {"<": True, "<=": False, ">": True, ">=": False}


class Ref:
    """A quantity in a condition: an input (``v``, ``mp``), a threshold (``T.x``) or a parameter (``P.x``)."""

    __slots__ = ("kind", "name")

    def __init__(self, kind: str, name: str):
        self.kind = kind  # "input", "threshold" or "param"
        self.name = name

    @property
    def expr(self) -> str:
        """Python source that reads the quantity from ``c``."""
        return f"c.p.{self.name}" if self.kind == "param" else f"c.{self.name}"

    @property
    def local(self) -> str:
        """Python source in a compiled panel function (locals ``v``, ``mp``, ``p``, ``c``)."""
        return {"input": self.name, "param": f"p.{self.name}", "threshold": f"c.{self.name}"}[self.kind]

    def value(self, c):
        return getattr(c.p, self.name) if self.kind == "param" else getattr(c, self.name)

    def __repr__(self) -> str:
        return {"input": "", "threshold": "T.", "param": "P."}[self.kind] + self.name

    def _cmp(self, op, other):
        if not isinstance(other, Ref):
            raise TypeError(f"compare {self!r} with T.<threshold> or P.<parameter>, not {other!r}")
        return Cmp(self, op, other)

    def __lt__(self, other):
        return self._cmp("<", other)

    def __le__(self, other):
        return self._cmp("<=", other)

    def __gt__(self, other):
        return self._cmp(">", other)

    def __ge__(self, other):
        return self._cmp(">=", other)


class _Namespace:
    def __init__(self, kind):
        self._kind = kind

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        return Ref(self._kind, name)


V = Ref("input", "v")
MP = Ref("input", "mp")
T = _Namespace("threshold")
P = _Namespace("param")


class Cond:
    """A conjunction of atoms (``atoms == ()`` is always true)."""

    def __init__(self, atoms: tuple = ()):
        self.atoms = tuple(atoms)

    @property
    def source(self) -> str:
        return " and ".join(a.expr for a in self.atoms) or "True"

    def __getattr__(self, name):  # ``array`` and ``scalar`` are compiled on first use (import time)
        if name == "array":
            body = " & ".join(f"({a.expr})" for a in self.atoms) or "True"
        elif name == "scalar":
            body = self.source
        else:
            raise AttributeError(name)
        fn = eval(f"lambda c: {body}")  # noqa: S307 - source built from the atoms
        self.__dict__[name] = fn
        return fn

    def code(self, approx: frozenset = frozenset()) -> str:
        """Python source of the condition for a compiled panel function (short-circuit ``and``).

        Atoms comparing with a threshold named in ``approx`` are guarded: they
        call ``_undecided()`` within a relative :data:`GUARD` of it.
        """
        return " and ".join(a.atom_code(approx) for a in self.atoms) or "True"

    def __and__(self, other: "Cond") -> "Cond":
        return Cond(self.atoms + other.atoms)

    def __repr__(self) -> str:
        return " & ".join(map(repr, self.atoms)) or "ALWAYS"


#: Relative half-width of the band around an approximate threshold in which a guarded
#: comparison refuses to decide (docs/performance.md: the scalar path's and the kernel's
#: thresholds differ from numpy's by at most ~20 ulp, 4.4e-15; 1e-12 leaves a factor 200).
GUARD = 1e-12
_LO, _HI = 1.0 - GUARD, 1.0 + GUARD


class Undecided(Exception):
    """A guarded comparison was too close to call; the caller recomputes exactly."""


def _undecided():
    raise Undecided


#: Globals of compiled panel functions.
CODE_GLOBALS = {"_undecided": _undecided, "_LO": _LO, "_HI": _HI}

class Cmp(Cond):
    """Atom ``lhs op rhs`` (``lhs`` is ``V`` or ``MP``)."""

    def __init__(self, lhs: Ref, op: str, rhs: Ref):
        self.lhs, self.op, self.rhs = lhs, op, rhs
        super().__init__((self,))

    @property
    def expr(self) -> str:
        return f"{self.lhs.expr} {self.op} {self.rhs.expr}"

    def atom_code(self, approx: frozenset) -> str:
        x, t = self.lhs.local, self.rhs.local
        if self.rhs.kind == "threshold" and self.rhs.name in approx:
            return f"(_undecided() if (t := {t}) * _LO <= {x} <= t * _HI else {x} {self.op} t)"
        return f"{x} {self.op} {t}"

    def __invert__(self) -> "Cmp":
        return Cmp(self.lhs, NEGATED[self.op], self.rhs)

    def __repr__(self) -> str:
        return f"{self.lhs!r} {self.op} {self.rhs!r}"


class Flag(Cond):
    """Atom: a boolean attribute of ``PanelInputs`` (e.g. ``exp18_inside``), which may depend on v."""

    def __init__(self, name: str):
        self.name = name
        super().__init__((self,))

    @property
    def expr(self) -> str:
        return f"c.{self.name}"

    def atom_code(self, approx: frozenset) -> str:
        return f"c.{self.name}"

    def __repr__(self) -> str:
        return f"Flag({self.name!r})"


#: The condition that always holds (the last rule of every table).
ALWAYS = Cond(())
