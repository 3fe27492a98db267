"""Fields of a frozen dataclass that an instance makes on first access (the scalar path's Outcome).

An :class:`~dustmap.Outcome` of one collision (:mod:`dustmap.model.scalar`)
costs more to hold than to compute: its three :class:`~dustmap.Products`, of
two (3,) arrays and a dict of numpy scalars each, take about as long to make as
the classification and all the products functions together.  Everything is
*computed* when :func:`dustmap.outcome` returns (every products function has
run, any floating-point warning has been raised); only the objects holding the
values of a branch are made when that branch is first read.

Such an instance keeps ``(make, arg)`` under :data:`PENDING` in its
``__dict__``; ``make(arg, name)`` returns the value of the field ``name``.  The
first access of a field stores it as an ordinary field (from then on
:class:`Pending` is not consulted for it: a non-data descriptor, an instance's
own field comes first); when the last one is made, :data:`PENDING` is dropped
and the instance is the same as one made eagerly.  Pickling and copying make
every field first (the class's ``__getstate__``), so a copy is eager.
Instances made by the dataclass constructor (the batch path) hold nothing
pending and are not affected.
"""

from __future__ import annotations

__all__ = ["PENDING", "Pending", "made", "pending_fields"]

#: Key of an instance's ``__dict__`` holding ``(make, arg)`` while some of its fields are pending.
PENDING = "_pending"


def made(obj) -> dict:
    """``obj.__dict__`` with every pending field made (a no-op when none is)."""
    d = obj.__dict__
    if PENDING in d:
        for name in type(obj).__pending_fields__:
            if name not in d:
                getattr(obj, name)
    return d


class Pending:
    """A dataclass field that an instance may hold pending (module docstring)."""

    __slots__ = ("name", "fields")

    def __init__(self, name: str, fields: frozenset):
        self.name, self.fields = name, fields

    def __get__(self, obj, cls=None):
        if obj is None:
            return self
        d = obj.__dict__
        name = self.name
        pending = d.get(PENDING)
        if pending is None:  # nothing pending (or another thread has just made the last field)
            try:
                return d[name]
            except KeyError:
                raise AttributeError(f"{type(obj).__name__!r} object has no attribute {name!r}") from None
        value = d.setdefault(name, pending[0](pending[1], name))  # setdefault: two threads at once keep one
        if d.keys() >= self.fields:  # the last one made: drop PENDING
            d.pop(PENDING, None)
        return value


def pending_fields(cls: type, *names: str) -> type:
    """Let instances of the frozen dataclass ``cls`` hold the fields ``names`` pending.

    Call it after ``@dataclass`` (a descriptor in the class body would become the field's
    default).  Adds ``__getstate__`` (pickle, copy): the fields, pending ones made first.
    """
    fields = frozenset(names)
    for name in names:
        if name not in cls.__dataclass_fields__:
            raise ValueError(f"{cls.__name__} has no field {name!r}")
        setattr(cls, name, Pending(name, fields))
    cls.__pending_fields__ = names
    cls.__getstate__ = made
    return cls
