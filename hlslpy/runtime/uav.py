"""Unordered-access views for shaders: RW textures and buffers, hidden counters, atomics.

Every write and atomic is applied for the active lanes *in lane order*, which is the order a
serial GPU would run them (rasterization order for pixel shaders, thread order for compute),
so results are deterministic: many lanes storing to one address leave the last lane's value,
``InterlockedAdd`` hands out original values as a running sum, ``IncrementCounter`` counts up
lane by lane.  Reads past the end return 0 and writes past the end are dropped (D3D11.3
§5.3.3 out-of-bounds UAV access).

The views wrap numpy arrays that alias the resource's memory (the pipeline passes views of
its raw bytes), so writes land in the resource.

A view's ``_recorder`` (None except under hlslpy.debug.history's pixel history) is told of
every store, atomic, counter, Append and Consume before or after it applies; it keeps only the
lanes of ``Context.watch`` (the watched pixel's invocations), so normal runs pay one test.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import RuntimeShaderError
from .structured import _parts, read_element, write_element
from .structured import lanes as _lanes
from .structured import ordered_store as _ordered_store

_UINT_MAX = 0xFFFFFFFF


def _active(c: Any, m: Any) -> np.ndarray:
    """Lanes whose UAV accesses take effect: active in ``m`` and real invocations (``c.live``,
    which excludes pixel-shader helper lanes, 16.12.2)."""
    a = np.ones(c.n, bool) if m is None else np.asarray(m, bool)
    live = getattr(c, "live", None)
    return a if live is None else a & live


class _Indexed:
    """Shared addressing: a flat element array plus the shape used to index it."""

    data: np.ndarray          # (elements...) or structured
    shape: tuple[int, ...]    # index space, e.g. (H, W) for a 2D texture, (count,) for buffers
    _recorder: Any = None     # pixel history's access recorder (hlslpy.debug.history), or None

    def _flat_index(self, index: Any, n: int) -> tuple[np.ndarray, np.ndarray]:
        idx = np.asarray(index).astype(np.int64)
        dims = len(self.shape)
        if dims == 1:
            i = _lanes(idx, n, 0)
            ok = (i >= 0) & (i < self.shape[0])
            return np.where(ok, i, 0), ok
        i = _lanes(idx, n, 1)
        # texture coordinates are (x, y[, z]); storage is (..., y, x)
        coords = [i[..., k] for k in range(dims)]
        ok = np.ones(n, bool)
        flat = np.zeros(n, np.int64)
        extents = self.shape[::-1]          # (W, H[, D])
        mul = 1
        for k in range(dims):
            ok &= (coords[k] >= 0) & (coords[k] < extents[k])
            flat += np.where(ok, coords[k], 0) * mul
            mul *= extents[k]
        return np.where(ok, flat, 0), ok


class RWTextureView(_Indexed):
    """``RWTexture1D/2D/3D<T>`` and ``RWBuffer<T>``: ``t[i]`` reads and writes, atomics.

    ``data`` is (W,), (H, W), (D, H, W) with an optional last channel axis, in the element's
    shader type (uint32, int32, float32).
    """

    def __init__(self, data: np.ndarray, *, dims: int, name: str = "uav"):
        self.name = name
        a = np.asarray(data)
        self.channels = a.shape[dims] if a.ndim > dims else 0
        self.shape = a.shape[:dims]
        self.data = a
        self.flat = a.reshape((-1, self.channels) if self.channels else (-1,))

    def hlsl_load(self, c: Any, m: Any, index: Any) -> np.ndarray:
        i, ok = self._flat_index(index, c.n)
        if not len(self.flat):                 # no elements (an unbound view): every read is 0
            return np.zeros((c.n,) + self.flat.shape[1:], self.flat.dtype)
        v = self.flat[i]
        zero = np.zeros((), self.flat.dtype)
        return np.where(ok.reshape(ok.shape + (1,) * (v.ndim - 1)), v, zero)

    hlsl_Load = hlsl_load

    def hlsl_store(self, c: Any, m: Any, index: Any, value: Any) -> None:
        i, ok = self._flat_index(index, c.n)
        act = _active(c, m) & ok
        if self._recorder is not None:
            self._recorder.store(self, c, _active(c, m), ok, index, i, value, "store")
        if not act.any():
            return
        v = _lanes(np.asarray(value, self.flat.dtype), c.n, 1 if self.channels else 0)
        _ordered_store(self.flat, i[act], v[act])

    def atomic(self, c: Any, m: Any, op: str, index: Any, value: Any, compare: Any = None) -> np.ndarray:
        if self.channels > 1:
            raise RuntimeShaderError(f"Interlocked{op} needs a single-component 32-bit integer UAV, '{self.name}' has {self.channels}")
        i, ok = self._flat_index(index, c.n)
        act = _active(c, m) & ok
        orig = serial_atomic(self.flat.reshape(-1), i, act, op, value, compare, c.n)
        if self._recorder is not None:
            self._recorder.atomic(self, c, _active(c, m), ok, index, op, value, compare, orig)
        return orig

    def hlsl_GetDimensions(self, c: Any, m: Any) -> tuple:
        ext = self.shape[::-1]
        return (None, *[np.uint32(e) for e in ext])


class RWStructuredBufferView(_Indexed):
    """``RWStructuredBuffer<T>`` / ``StructuredBuffer<T>`` over a numpy structured array, with
    the hidden counter (IncrementCounter / DecrementCounter) and Append/Consume.

    ``element`` is the HLSL element type (nested structs, arrays, column_major matrices are
    read and written through hlslpy.runtime.structured); without it the dtype's fields are the
    struct's members.  ``writable`` False is a StructuredBuffer SRV."""

    def __init__(self, data: np.ndarray, *, counter: int = 0, name: str = "buffer",
                 element: Any = None, writable: bool = True):
        self.name = name
        self.data = data
        self.shape = (len(data),)
        self.counter = int(counter)
        self.element = element
        self.writable = writable

    def hlsl_load(self, c: Any, m: Any, index: Any) -> Any:
        i, ok = self._flat_index(index, c.n)
        if not len(self.data):                 # no elements (an unbound view): every read is 0
            return _zero_out(read_element(np.zeros((c.n,) + self.data.shape[1:], self.data.dtype),
                                         self.element))
        v = read_element(self.data[i], self.element)
        return _masked(v, ok)

    hlsl_Load = hlsl_load

    def hlsl_load_member(self, c: Any, m: Any, index: Any, member: str) -> Any:
        """``buf[index].member``: gathers that member only, not the whole record."""
        if not len(self.data) or not self.data.dtype.names:
            return self.hlsl_load(c, m, index)[member]
        for n, ft, rm in _parts(self.data, self.element, False):
            if "m_" + n == member:
                i, ok = self._flat_index(index, c.n)
                return _masked(read_element(self.data[n][i], ft, rm), ok)
        return self.hlsl_load(c, m, index)[member]

    def hlsl_store(self, c: Any, m: Any, index: Any, value: Any) -> None:
        self._store(c, m, index, value, "store")

    def _store(self, c: Any, m: Any, index: Any, value: Any, kind: str) -> None:
        i, ok = self._flat_index(index, c.n)
        act = _active(c, m) & ok
        if self._recorder is not None:
            self._recorder.store(self, c, _active(c, m), ok, index, i, value, kind)
        if not act.any():
            return
        write_element(self.data, i[act], value, self.element, act)

    def hlsl_IncrementCounter(self, c: Any, m: Any) -> np.ndarray:
        return self._count(c, m, +1, "IncrementCounter")

    def hlsl_DecrementCounter(self, c: Any, m: Any) -> np.ndarray:
        return self._count(c, m, -1, "DecrementCounter")

    def _count(self, c: Any, m: Any, step: int, kind: str | None) -> np.ndarray:
        """The hidden counter, lane by lane in lane order: an increment hands each active lane
        the value before its own increment, a decrement the value after its own decrement."""
        act = _active(c, m)
        k = np.cumsum(act) - (act if step > 0 else 0)
        out = np.where(act, self.counter + step * k, 0).astype(np.int64).astype(np.uint32)
        if self._recorder is not None and kind is not None:
            self._recorder.counter(self, c, act, kind, out)
        self.counter += step * int(act.sum())
        return out

    def hlsl_Append(self, c: Any, m: Any, value: Any) -> None:
        self._store(c, m, self._count(c, m, +1, None), value, "Append")

    def hlsl_Consume(self, c: Any, m: Any) -> Any:
        slot = self._count(c, m, -1, None)
        out = self.hlsl_load(c, m, slot)
        if self._recorder is not None:
            i, ok = self._flat_index(slot, c.n)
            self._recorder.consume(self, c, _active(c, m), ok, i, out)
        return out

    def hlsl_GetDimensions(self, c: Any, m: Any) -> tuple:
        return (None, np.uint32(len(self.data)), np.uint32(self.data.dtype.itemsize))

    def atomic(self, c: Any, m: Any, op: str, index: Any, value: Any, compare: Any = None,
               field: str | None = None) -> np.ndarray:
        i, ok = self._flat_index(index, c.n)
        act = _active(c, m) & ok
        col = self.data[field] if field else self.data
        orig = serial_atomic(col, i, act, op, value, compare, c.n)
        if self._recorder is not None:
            self._recorder.atomic(self, c, _active(c, m), ok, index, op, value, compare, orig, field)
        return orig


def _masked(v: Any, ok: np.ndarray) -> Any:
    """Out-of-bounds lanes read 0 (every member of a struct)."""
    if isinstance(v, dict):
        return {k: _masked(x, ok) for k, x in v.items()}
    v = np.asarray(v)
    return np.where(ok.reshape(ok.shape + (1,) * (v.ndim - 1)), v, np.zeros((), v.dtype))


def _zero_out(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _zero_out(x) for k, x in v.items()}
    return np.zeros_like(v)


def serial_atomic(mem: np.ndarray, addr: np.ndarray, act: np.ndarray, op: str, value: Any,
                  compare: Any, n: int) -> np.ndarray:
    """Apply an atomic for the active lanes one by one in lane order; returns each lane's
    original value (0 for inactive lanes).  Vectorized: closed forms for Add and Exchange,
    otherwise one pass per *rank within an address* (at most the largest contention)."""
    dt = mem.dtype
    val = np.broadcast_to(np.asarray(value).astype(dt), (n,))
    cmp = None if compare is None else np.broadcast_to(np.asarray(compare).astype(dt), (n,))
    orig = np.zeros(n, dt)
    lanes = np.flatnonzero(act)
    if not len(lanes):
        return orig
    a = addr[lanes]
    order = np.argsort(a, kind="stable")
    lanes_s, a_s = lanes[order], a[order]
    start = np.ones(len(a_s), bool)
    start[1:] = a_s[1:] != a_s[:-1]
    seg = np.cumsum(start) - 1
    first = np.flatnonzero(start)
    rank = np.arange(len(a_s)) - first[seg]
    init = mem[a_s[first]]
    v_s = val[lanes_s]
    if op == "Add":
        wide = v_s.astype(np.uint64) if dt.kind == "u" else v_s.astype(np.int64)
        csum = np.cumsum(wide)
        seg_base = csum[first] - wide[first]
        excl = csum - wide - seg_base[seg]
        o = (init[seg].astype(wide.dtype) + excl)
        orig[lanes_s] = (o & 0xFFFFFFFF).astype(np.uint64).astype(np.uint32).view(dt) if dt.itemsize == 4 else o.astype(dt)
        last = np.r_[first[1:], len(a_s)] - 1
        total = init.astype(wide.dtype) + (csum[last] - seg_base)
        mem[a_s[first]] = (total & 0xFFFFFFFF).astype(np.uint64).astype(np.uint32).view(dt)
        return orig
    if op == "Exchange":
        prev = np.empty_like(v_s)
        prev[1:] = v_s[:-1]
        prev[first] = init
        orig[lanes_s] = prev
        last = np.r_[first[1:], len(a_s)] - 1
        mem[a_s[last]] = v_s[last]
        return orig
    fn = {"Min": np.minimum, "Max": np.maximum, "And": np.bitwise_and, "Or": np.bitwise_or,
          "Xor": np.bitwise_xor}.get(op)
    for r in range(int(rank.max()) + 1):
        sel = rank == r
        ad = a_s[sel]
        cur = mem[ad]
        orig[lanes_s[sel]] = cur
        v = v_s[sel]
        if fn is not None:
            mem[ad] = fn(cur, v)
        elif op in ("CompareExchange", "CompareStore"):
            assert cmp is not None
            hit = cur == cmp[lanes_s[sel]]
            mem[ad[hit]] = v[hit]
        else:  # pragma: no cover - the checker only allows the ops above
            raise RuntimeShaderError(f"unknown atomic operation Interlocked{op}")
    return orig
