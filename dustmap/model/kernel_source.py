"""The source of the compiled kernel, generated from the rule tables (no numba needed here).

:func:`kernel_source` writes, from :data:`~dustmap.model.panels.PANEL_RULES`,
:data:`~dustmap.model.panels.GROWTH_EXCEPTIONS`, the growth colours of the
outcome registry and the comparison forms of :mod:`dustmap.model.kernel_forms`,
a Python module with two loops over collisions, compiled by numba
(:mod:`dustmap.model.kernel`):

* ``classify_pass`` -- validate, order, type and classify every collision.
  All conditions of all eight tables are evaluated branch-free, as
  :func:`~dustmap.model.panels.evaluate_panel` does on arrays (the first rule
  that holds wins, the last rule is the default), so the loop vectorizes.
  Each rule's outcome is a constant *word*: label, alternative and their
  growth colours, each code + 1, in four bytes.  A collision is left *open*
  with the label :data:`NEEDS_VALUES` if its deciding rule is probabilistic or
  needs an Exp 18 polygon flag the kernel cannot decide exactly, and with
  :data:`NEEDS_NUMPY` if the rule needs a threshold without a kernel form or
  its velocity lies in the guard band of a threshold of its table.  Block by
  block (:data:`BLOCK`, while in cache), the open collisions are copied to
  compact buffers for :mod:`dustmap.model.kernel_fixup`.
* ``values_pass`` -- the same tables for compact collisions, given numpy's
  log10 of m_p and v (the polygon flags :data:`FLAG_NAMES`, counted as
  :mod:`dustmap.model.polygon` counts them) and numpy's probabilities
  (:data:`PROB_NAMES`; D22: a probability of 0 or 1 is a certain outcome).

The generated code also runs as plain Python (:func:`python_namespace`, for
tests).  Nothing of a parameter set is in the source: parameters and
constants come in the vector ``K`` (:func:`constant_names`).
"""

from __future__ import annotations

import re
import struct

import numpy as np

from .collision_types import TYPES
from .conditions import GUARD, Cmp, Flag, Ref
from .kernel_forms import CBRT_SOURCE, EXACT, FLAG_FORMS, FORMS, INTERMEDIATES
from .kernel_template import COMPACT, DECODE, FLAG_SOURCES, HEADER, NEEDS_NUMPY, NEEDS_VALUES, ORDER, PAIRS_PASS, POLYGON, STATIC_OUT, VALIDATE
from .outcomes import GROWTH, LABEL_CODES, NO_LABEL
from .panels import _GROWTH_OF, GROWTH_EXCEPTIONS, PANEL_RULES

__all__ = ["kernel_source", "constant_names", "python_namespace", "NEEDS_NUMPY", "NEEDS_VALUES", "FLAG_NAMES", "PROB_NAMES", "VALUE_TYPES", "BLOCK", "word"]

#: Collisions per block of ``classify_pass`` (inputs and outputs of a block stay in L2).
BLOCK = 2048
_FIX, _VALUES = 1 << 32, 1 << 33

_RULES = [r for rules in PANEL_RULES.values() for r in rules]
#: The velocity-dependent flags of the rule tables (derived in ``values_pass`` from the crossings).
FLAG_NAMES: tuple[str, ...] = tuple(sorted({a.name for r in _RULES for a in r.when.atoms if isinstance(a, Flag)}))
#: The computed probabilities of the rule tables (``Rule.p = T.<name>``), in the order ``values_pass`` takes them.
PROB_NAMES: tuple[str, ...] = tuple(sorted({r.p.name for r in _RULES if isinstance(r.p, Ref) and r.p.kind == "threshold"}))


def _uses_value(r, name: str) -> bool:
    return any(isinstance(a, Flag) and a.name == name for a in r.when.atoms) or (isinstance(r.p, Ref) and r.p.name == name)


#: Flag or probability name -> the type codes whose rule tables use it (the only collisions that need it).
VALUE_TYPES: dict[str, tuple[int, ...]] = {
    name: tuple(code for code, panel in enumerate(TYPES) if any(_uses_value(r, name) for r in PANEL_RULES[panel])) for name in FLAG_NAMES + PROB_NAMES
}

_STATIC = ("r_m", "phi_c", "brk", "m_lo", "m_hi", "v_lo", "v_hi", "phi_lo")


def word(label: int, alt: int = NO_LABEL, growth: int | None = None, alt_growth: int = -1) -> int:
    """The kernel's code of an outcome: label, alt, growth and alt growth, each + 1, in four bytes."""
    g = _GROWTH_OF[label] if growth is None else growth
    return (label + 1) | (alt + 1) << 8 | (g + 1) << 16 | (alt_growth + 1) << 24


class _Body:
    """One loop body: atoms, intermediates and constants are emitted on first use."""

    def __init__(self, values_known: bool, constants: list[str]):
        self.values_known = values_known
        self.lines: list[str] = []
        self.atoms: dict = {}  # key -> (value var, guard-band var or None) or None
        self.done: set = set()
        self.constants = constants  # shared by both passes: they read K at the same positions

    def uses(self, src: str) -> None:
        for name in re.findall(r"\bk_(\w+)", src):
            if name not in self.constants:
                self.constants.append(name)

    def need(self, name: str) -> None:
        if name not in self.done:
            src, deps = INTERMEDIATES[name]
            for d in deps:
                self.need(d)
            self.uses(src)
            self.lines.append(f"{name} = {src}")
            self.done.add(name)

    def atom(self, a):
        """(value var, guard-band var or None) of a comparison; None if the kernel has no form for it."""
        key = (a.lhs.name, a.op, a.rhs.kind, a.rhs.name)
        if key not in self.atoms:
            self.atoms[key] = self._cmp(a, f"a{len(self.atoms)}")
        return self.atoms[key]

    def _cmp(self, a: Cmp, var: str):
        x = {"v": "vv", "mp": "mp"}[a.lhs.name]
        exact = "p_" + a.rhs.name if a.rhs.kind == "param" else EXACT.get(a.rhs.name)
        if exact is not None:
            self.uses("k_" + exact)
            self.lines.append(f"{var} = {x} {a.op} k_{exact}")
            return var, None
        form = FORMS.get(a.rhs.name)
        if form is None or x != "vv":
            return None
        for n in form.needs:
            self.need(n)
        vals, bands = [], []
        for j, (lhs, rhs, k) in enumerate(form.parts):
            self.uses(lhs + " " + rhs)
            lv, rv = f"lhs{j}_{var}", f"rhs{j}_{var}"
            self.lines += [f"{lv} = {lhs}", f"{rv} = {rhs}"]
            vals.append(f"({lv} {a.op} {rv})")
            bands.append(f"(abs({lv} - {rv}) <= {k * GUARD!r} * {rv})")
        join = " & " if a.op in (">", ">=") else " | "  # v op max(t_j): every part (>=) or any part (<)
        self.lines += [f"{var} = {join.join(vals)}", f"u_{var} = {' | '.join(bands)}"]
        return var, f"u_{var}"

    def flag(self, a: Flag) -> tuple[str, str]:
        """(value, decided) sources of a polygon flag."""
        if self.values_known:
            return f"({FLAG_SOURCES[a.name]})", "True"
        if a.name not in FLAG_FORMS:
            return "False", "False"
        val, known, deps = FLAG_FORMS[a.name]
        for d in deps:
            self.need(d)
        return val, known

    def rule(self, r, code: int, prob: bool) -> list[str]:
        """Append ``r<code> = <word> if <holds> else r<code>`` (and ``q<code>``, the probability, if ``prob``);
        returns the rule's guard-band vars."""
        vals, bands, maybe, unknown = [], [], [], False
        for a in r.when.atoms:
            if isinstance(a, Flag):
                val, known = self.flag(a)
                vals.append(f"({val} | (not {known}))")
                maybe.append(f"(not {known})")
                continue
            got = self.atom(a)
            if got is None:
                unknown = True
            else:
                vals.append(got[0])
                bands += [got[1]] if got[1] else []
        w, q = self._outcome(r, unknown)
        holds = " & ".join(vals) or "True"
        if maybe:  # an undecided flag: values_pass decides (unless an earlier rule holds)
            w = f"({_VALUES} if ({' | '.join(maybe)}) else {w})"
        self.lines.append(f"r{code} = {w} if {holds} else r{code}")
        if prob:
            self.lines.append(f"q{code} = {q} if {holds} else q{code}")
        return bands

    def _outcome(self, r, unknown: bool) -> tuple[str, str]:
        """Word and probability of a rule (D22: a probability of 0 or 1 is a certain outcome)."""
        if unknown:
            return str(_FIX), "1.0"
        lab = LABEL_CODES[r.label]
        if r.alt is None:
            return str(word(lab)), "1.0"
        if not self.values_known:
            return str(_VALUES), "1.0"
        x = f"pr_{r.p.name}[i]" if isinstance(r.p, Ref) and r.p.kind == "threshold" else f"k_p_{r.p.name}" if isinstance(r.p, Ref) else repr(float(r.p))
        self.uses(x)
        alt = LABEL_CODES[r.alt]
        w = f"({word(alt)} if {x} <= 0.0 else ({word(lab)} if {x} >= 1.0 else {word(lab, alt, alt_growth=_GROWTH_OF[alt])}))"
        return w, f"(1.0 if {x} <= 0.0 else {x})"

    def panel(self, code: int, panel: str) -> bool:
        """``r<code>``: the word of the first rule that holds; ``u<code>``: a guard band of the table was hit;
        ``q<code>``: the probability (values pass, tables with a probabilistic rule; returns whether)."""
        rules = PANEL_RULES[panel]
        prob = self.values_known and any(r.alt is not None for r in rules)
        w, q = self._outcome(rules[-1], False)
        self.lines.append(f"r{code} = {w}")
        if prob:
            self.lines.append(f"q{code} = {q}")
        bands: list[str] = []
        for r in rules[-2::-1]:
            bands += self.rule(r, code, prob)
        for t, _, cond, _ in GROWTH_EXCEPTIONS:
            if t == panel:
                bands += [b for a in cond.atoms if isinstance(a, Cmp) and (got := self.atom(a)) and (b := got[1])]
        self.lines.append(f"u{code} = {' | '.join(dict.fromkeys(bands)) or 'False'}")
        return prob

    def exceptions(self) -> None:
        """Growth colours that differ from the label's (GROWTH_EXCEPTIONS), applied to the word ``w``."""
        for t, lab, cond, colour in GROWTH_EXCEPTIONS:
            got = [self.atom(a) if isinstance(a, Cmp) else None for a in cond.atoms]
            hit = " & ".join([f"(ct == {TYPES.index(t)})"] + [g[0] for g in got if g])
            lab1 = LABEL_CODES[lab] + 1
            if any(g is None for g in got):  # no kernel form for the condition: numpy decides
                self.lines.append(f"w = (w | {_FIX}) if ({hit} & (((w & 255) == {lab1}) | (((w >> 8) & 255) == {lab1}))) else w")
                continue
            x = (_GROWTH_OF[LABEL_CODES[lab]] + 1) ^ (GROWTH.index(colour) + 1)
            self.lines.append(f"w = (w ^ {x << 16}) if ({hit} & ((w & 255) == {lab1})) else w")
            self.lines.append(f"w = (w ^ {x << 24}) if ({hit} & (((w >> 8) & 255) == {lab1})) else w")


_F8, _I8, _B1 = "float64[::1]", "int8[::1]", "boolean[::1]"
_IN = "Array(float64, 1, 'C', readonly=True)"  # inputs: also read-only arrays (a writable one converts)


def _loop_body(values_known: bool, constants: list[str]) -> list[str]:
    b = _Body(values_known, constants)
    probs = [code for code, panel in enumerate(TYPES) if b.panel(code, panel)]
    b.lines.append(f"w = r{len(TYPES) - 1}")  # the collision's own table (selects, no integer products)
    b.lines += [f"w = r{c} if ct == {c} else w" for c in range(len(TYPES) - 2, -1, -1)]
    b.lines.append("u = " + " | ".join(f"(u{c} & (ct == {c}))" for c in range(len(TYPES))))
    b.exceptions()
    if not values_known:
        return ORDER.splitlines() + VALIDATE.splitlines() + b.lines + DECODE.splitlines() + STATIC_OUT.splitlines()
    prob = ["q = 1.0"] + [f"q = q{c} if ct == {c} else q" for c in probs] + ["prob_o[i] = q"]
    return ORDER.splitlines() + b.lines + DECODE.splitlines() + prob


def _classify_pass(constants: list[str]) -> str:
    body = _loop_body(False, constants)
    arrays = "m1, m2, v, phi1, phi2, K, label_o, alt_o, growth_o, altg_o, ctype_o, prob_o, brk_o, first_o, mp_o, mt_o, php_o, pht_o"
    sliced = ", ".join(a if a == "K" else f"{a}[b0:b1]" for a in arrays.split(", "))
    block = [
        '@njit(error_model="numpy", cache=True, pipeline_class=NoAliasCompiler)',
        f"def _block({arrays}):",
        "    prefer_wide_vectors()",
        "    nbad = 0",
        "    nopen = 0",
    ]
    block += [f"    k_{c} = K[{i}]" for i, c in enumerate(constants)]
    block += ["    for i in range(m1.size):"] + ["        " + x for x in body] + ["    return nbad, nopen", ""]
    sig = [_IN] * 6 + [_I8] * 5 + [_F8, _B1, _B1] + [_F8] * 4 + ["int64", "int64[::1]", _I8, "float64[:, ::1]", "int64"]
    head = [
        f'@njit("UniTuple(int64, 3)({", ".join(sig)})", error_model="numpy", cache=True)',
        f"def classify_pass({arrays}, b0, cidx, ckind, cval, j):",
        '    """Classify collisions b0... in blocks until the compact buffers could overflow; returns (stop, nbad, j)."""',
        "    nbad = 0",
        f"    while b0 < m1.size and cidx.size - j >= {BLOCK}:",
        f"        b1 = min(b0 + {BLOCK}, m1.size)",
        f"        bad, nopen = _block({sliced})",
        "        nbad += bad",
    ]
    head += ["        " + x for x in COMPACT.splitlines()]
    return "\n".join(block + [""] + head + ["    return b0, nbad, j", ""])


_V_OUTS = ("label_o", "alt_o", "growth_o", "altg_o", "prob_o")


def _values_pass(constants: list[str]) -> str:
    body = _loop_body(True, constants)
    probs = "".join(f"pr_{f}, " for f in PROB_NAMES)
    sig = [_F8] * 8 + ["float64[:, ::1]"] + [_F8] * len(PROB_NAMES) + ["int64[::1]"] + [_I8] * 4 + [_F8]
    outs = ", ".join("out_" + o for o in _V_OUTS)
    head = [
        f'@njit("int64({", ".join(sig)})", error_model="numpy", cache=True, pipeline_class=NoAliasCompiler)',
        f"def values_pass(m1, m2, v, phi1, phi2, K, lm, lv, edges, {probs}idx, {outs}):",
        '    """Classify compact collisions given numpy\'s log10 m_p, log10 v and probabilities; store the results at'
        ' idx; returns the number left to numpy."""',
        "    prefer_wide_vectors()",
        "    nopen = 0",
    ]
    head += [f"    {o} = np.empty(m1.size, dtype=np.{'float64' if o == 'prob_o' else 'int8'})" for o in _V_OUTS]
    head += [f"    k_{c} = K[{i}]" for i, c in enumerate(constants)]
    head += ["    " + x for x in (POLYGON.splitlines() if FLAG_NAMES else [])]
    head += ["    for i in range(m1.size):"] + ["        " + x for x in body]
    head += ["    for i in range(m1.size):  # into the part (a separate loop: the one above vectorizes)", "        g = idx[i]"]
    head += [f"        out_{o}[g] = {o}[i]" for o in _V_OUTS]
    return "\n".join(head + ["    return nopen", ""])


def _body() -> tuple[str, list[str]]:
    names = list(_STATIC)
    _classify_pass(names)
    values = _values_pass(names)
    main = _classify_pass(names)  # again, now unpacking every constant (values_pass may have added some)
    table = f"\n#: The names of the entries of K, in order.\nCONSTANT_NAMES = {tuple(names)!r}\n"
    return table + CBRT_SOURCE + "\n\n" + main + "\n\n" + values + "\n" + PAIRS_PASS, names


def kernel_source() -> str:
    """The complete module source for numba (deterministic: a function of the rule tables and forms)."""
    return HEADER + _body()[0]


def constant_names() -> list[str]:
    """Names of the entries of ``K`` in order: ``p_<parameter>``, the forms' constants, and the
    static ones (``r_m``, ``phi_c``, ``brk``, the input limits).  The generated module has them as
    ``CONSTANT_NAMES`` (what :func:`dustmap.model.kernel_batch.constants` reads: no regeneration per call)."""
    return _body()[1]


def _f2i(x: float) -> int:
    return struct.unpack("<q", struct.pack("<d", x))[0]


def _i2f(i: int) -> float:
    return struct.unpack("<d", struct.pack("<q", i))[0]


def python_namespace() -> dict:
    """The generated passes as plain Python functions (no numba; slow, for tests)."""
    import math

    ns = {"njit": lambda *a, **k: (lambda f: f), "f2i": _f2i, "i2f": _i2f, "math": math, "np": np}
    ns.update(NoAliasCompiler=None, prefer_wide_vectors=lambda: None)  # compiler hints only
    exec(_body()[0], ns)  # noqa: S102 - source generated from the rule tables
    return ns
