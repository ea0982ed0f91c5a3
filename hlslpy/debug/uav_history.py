"""UAV accesses of one pixel's invocations, for pixel history (hlslpy.debug.history).

During a draw the pixel history sets itself as the ``_recorder`` of the pixel shader's
runtime UAV objects (hlslpy.runtime.uav / buffers).  They report every store, atomic, hidden
counter operation, Append and Consume; :class:`AccessRecorder` keeps the accesses of the lanes
``Context.watch`` names (the pixel's invocations; -1 elsewhere), which survive the runtime's
65,536-lane chunks and compaction because ``watch`` is sliced and gathered with the lanes.

Accesses of real invocations only are reported (helper lanes and lanes that failed an early
depth/stencil test have no UAV side effects, D3D11.3 16.12.2 / 16.13).  Within one call the
lanes apply in lane order (rasterization order), so a lane's "before" is what the previous lane
writing the same address left, or the memory before the call.  Compute dispatches have no
pixel: their threads are never attributed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..runtime.buffers import ByteAddressBufferView
from ..runtime.structured import lanes as _lanes
from ..runtime.structured import read_element
from ..runtime.uav import RWStructuredBufferView, RWTextureView

_ATOMIC_RESULT = {"Min": np.minimum, "Max": np.maximum, "And": np.bitwise_and,
                  "Or": np.bitwise_or, "Xor": np.bitwise_xor}


@dataclass
class UAVAccess:
    """One UAV access made by a fragment's invocation.

    ``kind``: "store", "atomic" (``op`` "Add", "Exchange", ...), "IncrementCounter",
    "DecrementCounter", "Append", "Consume".  The address is ``texel`` (x[, y[, z]]) for typed
    UAVs, ``element`` (+ ``member`` for an atomic on a struct member) for structured buffers,
    ``offset`` (bytes) for raw buffers; counters have none.  ``value`` is what the access
    writes (an atomic's operand; ``compare`` its comparand), ``before`` what the address held
    before it (an atomic: the original value it returned), ``after`` what it left there;
    ``returned`` is what the shader got back (the original value, the counter value, the
    consumed element).  Out-of-bounds accesses (5.3.3: writes dropped, reads 0) say
    ``in_bounds`` False and have no ``before`` / ``after``."""

    slot: int
    view: str
    uav: int | None
    resource: int | None
    kind: str
    op: str | None = None
    texel: tuple[int, ...] | None = None
    element: int | None = None
    member: str | None = None
    offset: int | None = None
    value: Any = None
    compare: Any = None
    before: Any = None
    after: Any = None
    returned: Any = None
    in_bounds: bool = True

    @property
    def address(self) -> str:
        """``[3, 4]``, ``[17].next``, ``[byte 16]``: the address as the shader indexed it."""
        if self.texel is not None:
            return "[" + ", ".join(str(c) for c in self.texel) + "]"
        if self.element is not None:
            return f"[{self.element}]" + (f".{self.member}" if self.member else "")
        if self.offset is not None:
            return f"[byte {self.offset}]"
        return ""

    def to_json(self) -> dict[str, Any]:
        from .history import _plain

        return _plain(self)


class AccessRecorder:
    """The runtime UAV objects' recorder during one draw: accesses by fragment key."""

    def __init__(self, uavs: list[Any], oid: Any):
        self._uavs = uavs                     # the OM's UAV slots at the draw
        self._oid = oid                       # object -> capture id (None when unknown)
        self._slots: dict[int, tuple[int, str]] = {}
        self._attached: list[Any] = []
        self.accesses: dict[int, list[UAVAccess]] = {}

    def attach(self, shader: Any, resources: dict[str, Any]) -> None:
        """Become the recorder of the pixel shader's UAV objects (register u#)."""
        for b in shader.reflection.bindings:
            view = resources.get(b.name)
            if not b.register.startswith("u") or view is None or id(view) in self._slots:
                continue
            view._recorder = self
            self._slots[id(view)] = (int(b.register[1:]), b.name)
            self._attached.append(view)

    def detach(self) -> None:
        for view in self._attached:
            view._recorder = None
        self._attached.clear()

    # -- what the runtime objects call ---------------------------------------------------------

    def store(self, view: Any, c: Any, live: np.ndarray, ok: np.ndarray, index: Any,
              flat: np.ndarray, value: Any, kind: str) -> None:
        """Before a store (or Append) applies: ``flat`` are the element / word addresses."""
        for j in self._lanes(c, live):
            if isinstance(view, ByteAddressBufferView):
                self._raw_store(view, c, live, ok, index, flat, value, j)
                continue
            acc = self._new(view, c, j, kind, index)
            acc.value = _lane_value(view, value, j, c.n)
            acc.in_bounds = bool(ok[j])
            if acc.in_bounds:
                prev = np.flatnonzero(live[:j] & ok[:j] & (flat[:j] == flat[j]))
                acc.before = (_lane_value(view, value, int(prev[-1]), c.n) if len(prev)
                              else _memory(view, int(flat[j])))
                acc.after = acc.value
            if kind == "Append":
                acc.returned = acc.element
            self._add(c, j, acc)

    def atomic(self, view: Any, c: Any, live: np.ndarray, ok: np.ndarray, index: Any, op: str,
               value: Any, compare: Any, orig: np.ndarray, member: str | None = None) -> None:
        """After an atomic applied: ``orig`` is each lane's original value (0 out of bounds)."""
        dt = orig.dtype
        val = np.broadcast_to(np.asarray(value).astype(dt), (c.n,))
        cmp = None if compare is None else np.broadcast_to(np.asarray(compare).astype(dt), (c.n,))
        for j in self._lanes(c, live):
            acc = self._new(view, c, j, "atomic", index)
            acc.op, acc.member = op, member
            acc.value, acc.returned = val[j].item(), orig[j].item()
            acc.compare = None if cmp is None else cmp[j].item()
            acc.in_bounds = bool(ok[j])
            if acc.in_bounds:
                acc.before = orig[j].item()
                acc.after = _atomic_result(op, orig[j], val[j], None if cmp is None else cmp[j])
            self._add(c, j, acc)

    def counter(self, view: Any, c: Any, act: np.ndarray, kind: str, out: np.ndarray) -> None:
        """IncrementCounter / DecrementCounter: ``out`` is the value each lane got."""
        for j in self._lanes(c, act):
            acc = self._new(view, c, j, kind, None)
            acc.returned = int(out[j])
            self._add(c, j, acc)

    def consume(self, view: Any, c: Any, live: np.ndarray, ok: np.ndarray, flat: np.ndarray,
                out: Any) -> None:
        """After Consume: the element each lane read (0 past the end)."""
        for j in self._lanes(c, live):
            acc = self._new(view, c, j, "Consume", None)
            acc.element, acc.in_bounds = int(flat[j]), bool(ok[j])
            acc.returned = _lane_value(view, out, j, c.n)
            acc.before = acc.after = acc.returned if acc.in_bounds else None
            self._add(c, j, acc)

    # -- helpers -------------------------------------------------------------------------------

    @staticmethod
    def _lanes(c: Any, live: np.ndarray) -> list[int]:
        watch = getattr(c, "watch", None)
        if watch is None:
            return []
        return [int(j) for j in np.flatnonzero(live & (watch >= 0))]

    def _add(self, c: Any, j: int, acc: UAVAccess) -> None:
        self.accesses.setdefault(int(c.watch[j]), []).append(acc)

    def _new(self, view: Any, c: Any, j: int, kind: str, index: Any) -> UAVAccess:
        slot, name = self._slots.get(id(view), (-1, getattr(view, "name", "")))
        d3d = self._uavs[slot] if 0 <= slot < len(self._uavs) else None
        res = getattr(d3d, "resource", None)
        acc = UAVAccess(slot, name, None if d3d is None else self._oid(d3d),
                        None if res is None else self._oid(res), kind)
        if index is None:
            return acc
        if isinstance(view, RWTextureView):
            dims = len(view.shape)
            a = _lanes(np.asarray(index).astype(np.int64), c.n, 1 if dims > 1 else 0)[j]
            acc.texel = tuple(int(v) for v in np.atleast_1d(a)[:dims])
        elif isinstance(view, RWStructuredBufferView):
            acc.element = int(_lanes(np.asarray(index).astype(np.int64), c.n, 0)[j])
        elif isinstance(view, ByteAddressBufferView):
            acc.offset = int(_lanes(np.asarray(index).astype(np.int64), c.n, 0)[j]) & 0xFFFFFFFC
        return acc

    def _raw_store(self, view: ByteAddressBufferView, c: Any, live: np.ndarray, ok: np.ndarray,
                   address: Any, words: np.ndarray, value: Any, j: int) -> None:
        """A Store/Store2/3/4 of lane ``j``: each word's before is the last earlier lane's
        write to that word in this call, or memory."""
        k = words.shape[1]
        v = _lanes(np.asarray(value).astype(np.uint32), c.n, 0 if k == 1 else 1).reshape(c.n, k)
        acc = self._new(view, c, j, "store", address)
        acc.value = [int(x) for x in v[j]]
        acc.in_bounds = bool(ok[j].all())
        before = []
        for q in range(k):
            if not ok[j, q]:
                before.append(None)
                continue
            hit = (words[:j] == words[j, q]) & ok[:j] & live[:j, None]
            rows = np.flatnonzero(hit.any(axis=1))
            if len(rows):
                p = int(rows[-1])
                before.append(int(v[p, int(np.flatnonzero(hit[p])[-1])]))
            else:
                before.append(int(view.words[words[j, q]]))
        acc.before = before
        acc.after = [a if b is not None else None for a, b in zip(acc.value, before, strict=True)]
        if k == 1:
            acc.value, acc.before, acc.after = acc.value[0], acc.before[0], acc.after[0]
        self._add(c, j, acc)


def _atomic_result(op: str, orig: Any, val: Any, cmp: Any) -> Any:
    """What the atomic leaves at its address (its original value is ``orig``)."""
    if op == "Add":
        dt = np.asarray(orig).dtype
        wide = np.int64(orig) + np.int64(val)
        return np.array(wide & 0xFFFFFFFF, np.uint64).astype(np.uint32).view(dt).item()
    if op == "Exchange":
        return val.item()
    if op in ("CompareExchange", "CompareStore"):
        return (val if orig == cmp else orig).item()
    return _ATOMIC_RESULT[op](orig, val).item()


def _lane_value(view: Any, value: Any, j: int, n: int) -> Any:
    """Lane ``j`` of a value stored to ``view`` (uniform values are the same for every lane),
    as plain numbers: struct members by name, vectors and matrices as lists."""
    if isinstance(view, RWTextureView):
        v = _lanes(np.asarray(value, view.flat.dtype), n, 1 if view.channels else 0)[j]
        return v.tolist()
    data = view.data
    return _element_value(value, data.dtype, j, n, 0 if data.dtype.names else data.ndim - 1)


def _element_value(v: Any, dt: np.dtype, j: int, n: int, rank: int) -> Any:
    if dt.subdtype is not None and dt.subdtype[0].names:        # an array of structs
        return _element_value(v, dt.subdtype[0], j, n, rank + len(dt.subdtype[1]))
    if dt.names:
        return {name: _element_value(v["m_" + name], dt[name], j, n, rank) for name in dt.names}
    a = np.asarray(v)
    r = rank + len(dt.shape)
    return (a[j] if a.ndim > r else a).tolist()


def _memory(view: Any, flat: int) -> Any:
    """The element at ``flat`` as the shader would read it."""
    if isinstance(view, RWTextureView):
        return view.flat[flat].tolist()
    rec = read_element(view.data[flat:flat + 1], view.element)
    data = view.data
    return _element_value(rec, data.dtype, 0, 1, 0 if data.dtype.names else data.ndim - 1)
