"""Calling Prolog from Python through SWI-Prolog's C interface, without building Prolog text.

pyswip starts SWI-Prolog and loads ``libswipl``; its convenience layer (``Functor``, ``Query``)
converts every argument of a goal back into Python objects before it runs it and allocates term
references that are never freed, which is slow and grows memory over millions of calls. This
module talks to the same library directly (ctypes), with the few functions a call needs:

* Python values become Prolog terms: ``str`` → atom, ``int`` → integer, ``float`` → float,
  ``list`` → list, ``tuple`` ``(name, arg, ...)`` → compound ``name(arg, ...)``, :data:`VAR`
  → a fresh variable (each occurrence its own);
* results come back the same way (atoms as ``str``, unbound variables as :data:`VAR`, strings
  as ``str`` too);
* every call runs in a foreign frame that is discarded afterwards, so term references do not
  pile up, and its query is always closed.

It is used under the engine's lock, from the thread that started Prolog.
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_int64, c_size_t, c_void_p
from typing import Any

from pyswip import core as _core

_lib = _core._lib
_term = c_size_t
_atom = c_size_t
_functor = c_size_t


def _fn(name: str, restype: Any, *argtypes: Any) -> Any:
    f = getattr(_lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)
    return f


PL_open_foreign_frame = _fn("PL_open_foreign_frame", c_size_t)
PL_discard_foreign_frame = _fn("PL_discard_foreign_frame", None, c_size_t)
PL_new_term_refs = _fn("PL_new_term_refs", _term, c_int)
PL_new_term_ref = _fn("PL_new_term_ref", _term)
PL_new_atom_mbchars = _fn("PL_new_atom_mbchars", _atom, c_int, c_size_t, c_char_p)
PL_atom_mbchars = _fn("PL_atom_mbchars", c_int, _atom, POINTER(c_size_t), POINTER(c_char_p), ctypes.c_uint)
PL_new_functor = _fn("PL_new_functor_sz", _functor, _atom, c_size_t)
PL_put_atom = _fn("PL_put_atom", c_int, _term, _atom)
PL_put_int64 = _fn("PL_put_int64", c_int, _term, c_int64)
PL_put_float = _fn("PL_put_float", c_int, _term, c_double)
PL_put_nil = _fn("PL_put_nil", c_int, _term)
PL_put_variable = _fn("PL_put_variable", c_int, _term)
PL_cons_list = _fn("PL_cons_list", c_int, _term, _term, _term)
PL_cons_functor_v = _fn("PL_cons_functor_v", c_int, _term, _functor, _term)
PL_predicate = _fn("PL_predicate", c_void_p, c_char_p, c_int, c_char_p)
PL_open_query = _fn("PL_open_query", c_void_p, c_void_p, c_int, c_void_p, _term)
PL_next_solution = _fn("PL_next_solution", c_int, c_void_p)
PL_close_query = _fn("PL_close_query", c_int, c_void_p)
PL_exception = _fn("PL_exception", _term, c_void_p)
PL_term_type = _fn("PL_term_type", c_int, _term)
PL_get_atom = _fn("PL_get_atom", c_int, _term, POINTER(_atom))
PL_get_int64 = _fn("PL_get_int64", c_int, _term, POINTER(c_int64))
PL_get_float = _fn("PL_get_float", c_int, _term, POINTER(c_double))
PL_get_nchars = _fn("PL_get_nchars", c_int, _term, POINTER(c_size_t), POINTER(c_char_p), ctypes.c_uint)
PL_get_name_arity = _fn("PL_get_name_arity_sz", c_int, _term, POINTER(_atom), POINTER(c_size_t))
PL_get_arg = _fn("PL_get_arg_sz", c_int, c_size_t, _term, _term)
PL_get_list = _fn("PL_get_list", c_int, _term, _term, _term)
PL_register_atom = _fn("PL_register_atom", None, _atom)
PL_record = _fn("PL_record", c_void_p, _term)
PL_recorded = _fn("PL_recorded", c_int, c_void_p, _term)

_FLAGS = _core.PL_Q_NODEBUG | _core.PL_Q_CATCH_EXCEPTION
_CVT = 0x1 | 0x2 | 0x4 | 0x8 | 0x20 | 0x40 | 0x80  # atom, string, list, integer, float, variable, write
_REP_UTF8 = _core.REP_UTF8
_CVT_ATOM_INTEGER = 0x1 | 0x8


#: How many compounds of atoms are kept recorded (the percepts' facts and the like: a few hundred).
_MAX_RECORDS = 4096
#: How many atoms read from Prolog are kept registered and remembered by handle.
_MAX_ATOMS = 16384


class _Var:
    """An unbound variable in a result."""

    def __repr__(self) -> str:
        return "VAR"


VAR = _Var()


class PrologCallError(RuntimeError):
    """A call raised a Prolog exception (its text is the message)."""


class FastProlog:
    """Direct calls into the SWI-Prolog that pyswip started. Not thread-safe: lock around it."""

    def __init__(self) -> None:
        self._atoms: dict[str, int] = {}
        self._names: dict[int, str] = {}
        self._functors: dict[tuple[str, int], int] = {}
        self._predicates: dict[tuple[str, str, int], int] = {}
        self._records: dict[tuple, int] = {}  # compounds of atoms only (robot(zone, safe)), recorded once

    # -- Python → Prolog -----------------------------------------------------------------
    def atom(self, name: str) -> int:
        """The atom ``name``, any Unicode text (passed as UTF-8 with its length, so NUL is fine)."""
        a = self._atoms.get(name)
        if a is None:
            data = name.encode("utf-8", "surrogateescape")
            # PL_new_atom_* gives the atom registered (a reference count of 1): atom GC keeps it
            a = self._atoms[name] = PL_new_atom_mbchars(_REP_UTF8, len(data), data)
            self._names[a] = name
        return a

    def _functor(self, name: str, arity: int) -> int:
        key = (name, arity)
        f = self._functors.get(key)
        if f is None:
            f = self._functors[key] = PL_new_functor(self.atom(name), arity)
        return f

    def put(self, t: int, value: Any) -> None:
        """Make term reference ``t`` the Prolog term for ``value``."""
        if value is VAR:
            PL_put_variable(t)
        elif isinstance(value, str):
            PL_put_atom(t, self.atom(value))
        elif isinstance(value, bool):
            PL_put_atom(t, self.atom("true" if value else "false"))
        elif isinstance(value, int):
            PL_put_int64(t, value)
        elif isinstance(value, float):
            PL_put_float(t, value)
        elif isinstance(value, tuple):
            atoms_only = type(value[-1]) is str and all(type(a) is str for a in value)
            if atoms_only:
                rec = self._records.get(value)
                if rec is not None:  # a copy of the term recorded the first time (one C call)
                    PL_recorded(rec, t)
                    return
            n = len(value) - 1
            args = PL_new_term_refs(n)
            for i, arg in enumerate(value[1:]):
                self.put(args + i, arg)
            PL_cons_functor_v(t, self._functor(value[0], n), args)
            if atoms_only and len(self._records) < _MAX_RECORDS:
                self._records[value] = PL_record(t)
        elif isinstance(value, list):
            PL_put_nil(t)
            head = PL_new_term_ref()
            for item in reversed(value):
                self.put(head, item)
                PL_cons_list(t, head, t)
        else:
            raise TypeError(f"no Prolog term for {type(value).__name__} {value!r}")

    # -- Prolog → Python -----------------------------------------------------------------
    def _name(self, a: int) -> str:
        """The text of atom ``a`` (asked as UTF-8: PL_atom_chars gives Latin-1 or nothing)."""
        name = self._names.get(a)
        if name is None:
            size = c_size_t()
            s = c_char_p()
            if not PL_atom_mbchars(a, byref(size), byref(s), _REP_UTF8):
                return "<atom>"
            name = ctypes.string_at(s, size.value).decode("utf-8", "replace")
            # Only registered atoms are remembered by handle: an unregistered one may be collected
            # by atom GC and its handle reused for another atom (long texts such as events' are
            # read afresh each time, so that they do not fill the table).
            if len(name) <= 40 and len(self._names) < _MAX_ATOMS:
                PL_register_atom(a)
                self._names[a] = name
        return name

    def get(self, t: int) -> Any:
        """The Python value of term reference ``t``."""
        kind = PL_term_type(t)
        if kind == _core.PL_ATOM:
            a = _atom()
            PL_get_atom(t, byref(a))
            return self._name(a.value)
        if kind == _core.PL_INTEGER:
            i = c_int64()
            if PL_get_int64(t, byref(i)):
                return i.value
            return int(self._text(t, _CVT_ATOM_INTEGER))  # beyond int64: through its digits
        if kind == _core.PL_FLOAT:
            d = c_double()
            PL_get_float(t, byref(d))
            return d.value
        if kind == _core.PL_VARIABLE:
            return VAR
        if kind == _core.PL_NIL:
            return []
        if kind == _core.PL_LIST_PAIR:
            out = []
            rest = PL_new_term_ref()
            head = PL_new_term_ref()
            rest_val = t
            while PL_get_list(rest_val, head, rest):
                out.append(self.get(head))
                rest_val = rest
                rest = PL_new_term_ref()
            return out
        if kind == _core.PL_TERM:
            name = _atom()
            arity = c_size_t()
            PL_get_name_arity(t, byref(name), byref(arity))
            args = []
            arg = PL_new_term_ref()
            for i in range(1, arity.value + 1):
                PL_get_arg(i, t, arg)
                args.append(self.get(arg))
            return (self._name(name.value), *args)
        return self._text(t)

    def _text(self, t: int, cvt: int = _CVT) -> str:
        size = c_size_t()
        s = c_char_p()
        if PL_get_nchars(t, byref(size), byref(s), cvt | _REP_UTF8):
            return ctypes.string_at(s, size.value).decode("utf-8", "replace")
        return "<term>"

    # -- calls ---------------------------------------------------------------------------
    def call(self, module: str, name: str, inputs: list[Any], n_outputs: int) -> list[Any] | None:
        """Call module:name(inputs..., Outputs...) once; the outputs' values, or None if it fails."""

        def put(args: int) -> None:
            for i, value in enumerate(inputs):
                self.put(args + i, value)

        return self.call_built(module, name, len(inputs), put, n_outputs)

    def call_built(self, module: str, name: str, n_inputs: int, put: Callable[[int], None],
                   n_outputs: int, read: Callable[[int], Any] | None = None) -> list[Any] | None:
        """As :meth:`call`, with the inputs made by ``put(t)`` in term refs t .. t + n_inputs - 1
        (for terms built by compiled code: qlkb.instinctive.batchcall), and the first output read
        by ``read(t)`` instead of :meth:`get` if given."""
        arity = n_inputs + n_outputs
        key = (module, name, arity)
        pred = self._predicates.get(key)
        if pred is None:
            pred = self._predicates[key] = PL_predicate(name.encode(), arity, module.encode())
        fid = PL_open_foreign_frame()
        try:
            args = PL_new_term_refs(arity)
            put(args)
            qid = PL_open_query(None, _FLAGS, pred, args)
            try:
                if PL_next_solution(qid):
                    first = read if read is not None else self.get
                    return [first(args + n_inputs + k) if k == 0 else self.get(args + n_inputs + k)
                            for k in range(n_outputs)]
                exc = PL_exception(qid)
                if exc:
                    raise PrologCallError(self._message(exc))
                return None
            finally:
                PL_close_query(qid)
        finally:
            PL_discard_foreign_frame(fid)

    def _message(self, exc: int) -> str:
        return self._text(exc)
