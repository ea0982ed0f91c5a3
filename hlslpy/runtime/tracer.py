"""The recorder behind the tracing variant of generated code.

A traced module calls, after every statement, ``c.tracer.step(statement_id, mask, writes)``
with the values the statement wrote; function calls report ``enter``/``leave``, loops each
``iteration``, branches the lanes that took them, and ``return``/``discard`` their lanes.
The recorder keeps copies for a few lanes (one 2x2 quad when debugging a pixel), so a trace
costs milliseconds, and turns it into plain data: a list of :class:`TraceEvent`.  The debugger
(hlslpy.debug) adds sources, variable names and time travel on top.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class TraceEvent:
    """One thing that happened, for the recorded lanes.

    ``kind``: ``step`` (a statement ran), ``enter``/``leave`` (a function), ``branch`` (an
    ``if``: ``taken`` holds the lanes entering the then-branch), ``iteration`` (a loop started
    iteration ``value``), ``return``, ``discard``, ``append`` / ``restart`` (a geometry shader's ``Append`` with the
    emitted vertex in ``value``, ``RestartStrip``), ``fetch`` (a texture read: ``value`` is its
    :class:`~hlslpy.runtime.footprint.TextureFetch`).  ``active`` is the mask of the recorded lanes
    when it happened; ``writes`` maps variable ids to their new values (recorded lanes only).
    """

    index: int
    kind: str
    sid: int                         # statement id (index into the module's spans) or function id
    depth: int                       # call depth (0 = the entry point)
    active: np.ndarray
    writes: dict[int, Any] = field(default_factory=dict)
    taken: np.ndarray | None = None
    value: Any = None


def _pick(v: Any, lanes: np.ndarray, n: int, rank: Any = None) -> Any:
    """The recorded lanes of a value, always lane-first: a uniform value (``ndim == rank``, the
    runtime's convention, see core.put) is repeated for each recorded lane, so a uniform float3
    is never mistaken for three lanes.  ``rank`` is the codegen's tinfo (int or dict per field)."""
    if isinstance(v, dict):
        return {k: _pick(x, lanes, n, rank.get(k) if isinstance(rank, dict) else rank)
                for k, x in v.items()}
    if v is None:
        return None
    if not isinstance(rank, int):
        raise TypeError("a traced value needs its type's rank from codegen (tinfo)")
    return recorded_lanes(v, rank, lanes)


def recorded_lanes(v: Any, rank: int, lanes: np.ndarray) -> np.ndarray:
    """A copy of ``lanes`` of a runtime value, lane-first (a uniform value, ``ndim == rank``,
    repeated per lane).  ``take`` and a broadcasting store: a trace makes thousands of these."""
    a = np.asarray(v)
    if a.ndim > rank:
        return a.take(lanes, axis=0)
    out = np.empty((len(lanes),) + a.shape, a.dtype)
    out[...] = a
    return out


def _writes(items: tuple, lanes: np.ndarray, n: int) -> dict[int, Any]:
    """(variable id, value, tinfo) triples from generated code -> recorded values."""
    return {it[0]: _pick(it[1], lanes, n, it[2]) for it in items}


class Recorder:
    """Records the events of a traced run for ``lanes`` (indices into the run's lanes)."""

    def __init__(self, lanes: list[int] | np.ndarray | None = None, limit: int = 200_000):
        self.lanes = None if lanes is None else np.asarray(lanes, dtype=np.int64)
        self._events: list[TraceEvent] = []
        self._pending: list[Any] = []     # footprint.PendingFetch of reads not yet resolved
        self.depth = 0
        self.n = 0
        self.limit = limit
        self.truncated = False

    def bind(self, n: int) -> None:
        self.n = n
        if self.lanes is None:
            self.lanes = np.arange(min(n, 4))

    def _active(self, m: Any) -> np.ndarray:
        assert self.lanes is not None
        if m is None:
            return np.ones(len(self.lanes), bool)
        return np.asarray(m).take(self.lanes, axis=0)

    @property
    def events(self) -> list[TraceEvent]:
        """The events so far; texture footprints are computed here, all reads at once."""
        if self._pending:
            from .footprint import resolve

            resolve(self._pending)
            self._pending = []
        return self._events

    def _add(self, ev: TraceEvent) -> bool:
        if len(self._events) >= self.limit:
            self.truncated = True
            return False
        self._events.append(ev)
        return True

    def _relevant(self, m: Any) -> bool:
        return m is None or bool(np.asarray(m)[self.lanes].any())

    # -- the calls generated code makes
    def enter(self, fid: int, m: Any, params: tuple) -> None:
        """A function starts; ``params`` are (variable id, value) of its parameters."""
        self._add(TraceEvent(len(self._events), "enter", fid, self.depth, self._active(m),
                             _writes(params, self.lanes, self.n)))
        self.depth += 1

    def leave(self, fid: int, m: Any) -> None:
        self.depth -= 1
        self._add(TraceEvent(len(self._events), "leave", fid, self.depth, self._active(m)))

    def step(self, sid: int, m: Any, writes: tuple) -> None:
        self._add(TraceEvent(len(self._events), "step", sid, self.depth, self._active(m),
                             _writes(writes, self.lanes, self.n)))

    def branch(self, sid: int, m: Any, taken: Any) -> None:
        self._add(TraceEvent(len(self._events), "branch", sid, self.depth, self._active(m),
                             taken=self._active(taken)))

    def iteration(self, sid: int, m: Any, it: int) -> None:
        self._add(TraceEvent(len(self._events), "iteration", sid, self.depth, self._active(m), value=it))

    def event(self, sid: int, m: Any, kind: str, value: Any, rank: Any = None) -> None:
        """``return`` (its value), ``discard``, ``append`` (the emitted vertex), ``restart``;
        ``rank`` is the value's tinfo from codegen, so a uniform value is never taken for lanes."""
        self._add(TraceEvent(len(self._events), kind, sid, self.depth, self._active(m),
                             value=_pick(value, self.lanes, self.n, rank)))

    def fetch(self, c: Any, sid: int, m: Any, view: Any, method: str, args: tuple, result: Any) -> None:
        """A texture read (Sample*, Load, ``t[i]``): the recorded lanes of its arguments now, its
        footprint (coordinates, LOD, texels and weights) when the events are read, batched with
        the run's other reads (footprint.resolve), so the fast path pays nothing."""
        from .footprint import gather

        assert self.lanes is not None
        active = self._active(m)
        read = gather(view, method, args, result, self.lanes, active, quads=bool(c.quads))
        if self._add(TraceEvent(len(self._events), "fetch", sid, self.depth, active, value=read.fetch)):
            self._pending.append(read)
