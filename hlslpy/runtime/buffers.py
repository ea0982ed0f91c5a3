"""Byte-address (raw) buffers for shaders: ``ByteAddressBuffer`` and ``RWByteAddressBuffer``.

``ByteAddressBuffer`` / ``RWByteAddressBuffer`` read and write 32-bit words at byte offsets
(``ld_raw`` / ``store_raw``): the address names a 32-bit value, so its two low bits are
ignored (the HLSL reference requires a multiple of 4), and every component past the end of
the view reads 0 / is not written, component by component (ld_raw: "Out of bounds
addressing on u#/t# of any given 32-bit component returns 0 for that component").  Stores and
``Interlocked*`` apply for the active lanes in lane order, like every UAV access
(hlslpy.runtime.uav), and are told to the view's ``_recorder`` when pixel history set one.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .structured import lanes as _lanes
from .structured import ordered_store as _ordered_store
from .uav import _active, serial_atomic


class ByteAddressBufferView:
    """``ByteAddressBuffer`` (read-only SRV) and ``RWByteAddressBuffer`` over 32-bit words
    (``words`` aliases the buffer's bytes: stores land in the resource)."""

    _recorder: Any = None     # pixel history's access recorder (hlslpy.debug.history), or None

    def __init__(self, words: np.ndarray, *, writable: bool = False, name: str = "buffer"):
        self.words = np.asarray(words).view(np.uint32).reshape(-1)
        self.writable = writable
        self.name = name

    def _addresses(self, c: Any, address: Any, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Word indices (n, k) of a k-word access and which are inside the view."""
        a = _lanes(np.asarray(address).astype(np.int64), c.n, 0) & 0xFFFFFFFC
        w = (a >> 2)[:, None] + np.arange(k)
        ok = w < self.words.size
        return np.where(ok, w, 0), ok

    def _load(self, c: Any, address: Any, k: int) -> np.ndarray:
        w, ok = self._addresses(c, address, k)
        if not self.words.size:
            v = np.zeros(w.shape, np.uint32)
        else:
            v = np.where(ok, self.words[w], np.uint32(0))
        return v[:, 0] if k == 1 else v

    def hlsl_Load(self, c: Any, m: Any, address: Any) -> np.ndarray:
        return self._load(c, address, 1)

    def hlsl_Load2(self, c: Any, m: Any, address: Any) -> np.ndarray:
        return self._load(c, address, 2)

    def hlsl_Load3(self, c: Any, m: Any, address: Any) -> np.ndarray:
        return self._load(c, address, 3)

    def hlsl_Load4(self, c: Any, m: Any, address: Any) -> np.ndarray:
        return self._load(c, address, 4)

    def _store(self, c: Any, m: Any, address: Any, value: Any, k: int) -> None:
        w, ok = self._addresses(c, address, k)
        act = _active(c, m)[:, None] & ok
        if self._recorder is not None:
            self._recorder.store(self, c, _active(c, m), ok, address, w, value, "store")
        if not act.any():
            return
        v = _lanes(np.asarray(value).astype(np.uint32), c.n, 0 if k == 1 else 1).reshape(c.n, k)
        _ordered_store(self.words, w[act], v[act])     # row-major order = lane order

    def hlsl_Store(self, c: Any, m: Any, address: Any, value: Any) -> None:
        self._store(c, m, address, value, 1)

    def hlsl_Store2(self, c: Any, m: Any, address: Any, value: Any) -> None:
        self._store(c, m, address, value, 2)

    def hlsl_Store3(self, c: Any, m: Any, address: Any, value: Any) -> None:
        self._store(c, m, address, value, 3)

    def hlsl_Store4(self, c: Any, m: Any, address: Any, value: Any) -> None:
        self._store(c, m, address, value, 4)

    def _atomic(self, c: Any, m: Any, op: str, dest: Any, value: Any, compare: Any = None) -> tuple:
        w, ok = self._addresses(c, dest, 1)
        act = _active(c, m) & ok[:, 0]
        mem = self.words.view(np.int32) if np.asarray(value).dtype == np.int32 else self.words
        orig = serial_atomic(mem, w[:, 0], act, op, value, compare, c.n)
        if self._recorder is not None:
            self._recorder.atomic(self, c, _active(c, m), ok[:, 0], dest, op, value, compare, orig)
        return None, orig.view(np.uint32) if orig.dtype != np.uint32 else orig

    def hlsl_GetDimensions(self, c: Any, m: Any) -> tuple:
        """The view's size in bytes."""
        return None, np.uint32(self.words.size * 4)

    def __repr__(self) -> str:
        kind = "RWByteAddressBuffer" if self.writable else "ByteAddressBuffer"
        return f"<{kind} {self.name} {self.words.size * 4} bytes>"


def _interlocked(op: str, compares: bool) -> Any:
    if compares:
        def method(self: ByteAddressBufferView, c: Any, m: Any, dest: Any, compare: Any, value: Any) -> tuple:
            return self._atomic(c, m, op, dest, value, compare)
    else:
        def method(self: ByteAddressBufferView, c: Any, m: Any, dest: Any, value: Any) -> tuple:  # type: ignore[misc]
            return self._atomic(c, m, op, dest, value)
    method.__name__ = f"hlsl_Interlocked{op}"
    method.__doc__ = f"Interlocked{op} on the 32-bit word at byte offset ``dest`` (lane order)."
    return method


# RWByteAddressBuffer::Interlocked* (the generated code calls them by their HLSL names)
for _op in ("Add", "And", "Or", "Xor", "Max", "Min", "Exchange", "CompareExchange", "CompareStore"):
    setattr(ByteAddressBufferView, f"hlsl_Interlocked{_op}", _interlocked(_op, _op.startswith("Compare")))
