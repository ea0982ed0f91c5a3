"""Structured-buffer elements as numpy records: nested structs, arrays and matrices.

A ``StructuredBuffer<S>`` element is a numpy structured dtype that mirrors the
structured-buffer layout of hlslpy.lang.layout (tight packing, the element's stride as
itemsize); ``element_dtype`` builds it.  ``read_element`` / ``write_element`` turn records
into runtime values (structs as dicts, column_major matrices -- stored column after column --
transposed back to row-first values, bools as bool) and back.  Many lanes writing one
element leave the last lane's value (lane order is the serial order of a GPU).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..lang import types as T
from ..lang.layout import structured_layout


def lanes(x: Any, n: int, rank: int) -> np.ndarray:
    """``x`` with a lane axis: uniform values (``rank`` dims) are broadcast to ``n`` lanes."""
    a = np.asarray(x)
    if a.ndim == rank:
        return np.broadcast_to(a, (n,) + a.shape)
    return a


def ordered_store(target: np.ndarray, idx: np.ndarray, values: np.ndarray) -> None:
    """``target[idx] = values`` where, for repeated addresses, the last lane wins."""
    rev_idx = idx[::-1]
    _, first = np.unique(rev_idx, return_index=True)
    keep = len(idx) - 1 - first
    target[idx[keep]] = values[keep]


_KIND_DTYPE = {T.ScalarKind.DOUBLE: np.float64, T.ScalarKind.INT: np.int32,
               T.ScalarKind.UINT: np.uint32, T.ScalarKind.BOOL: np.uint32}


def _scalar_dtype(t: T.Type) -> np.dtype:
    k = T.scalar_kind(t)
    return np.dtype(_KIND_DTYPE.get(k, np.float32))   # float, half, min16float: float32


def element_dtype(t: T.Type, row_major: bool = False) -> np.dtype:
    """The numpy dtype of one structured-buffer element of type ``t`` (its stride as itemsize).
    column_major matrices (the default) are stored column after column: shape (cols, rows)."""
    lay = structured_layout(t, row_major)
    if isinstance(t, T.StructType):
        names, formats, offsets = [], [], []
        for m in lay.members:
            names.append(m.name)
            formats.append(_member_dtype(m.type, m.row_major))
            offsets.append(m.offset)
        return np.dtype({"names": names, "formats": formats, "offsets": offsets,
                         "itemsize": lay.stride})
    return _member_dtype(t, row_major)


def records(raw: np.ndarray, dtype: np.dtype) -> np.ndarray:
    """A buffer's bytes as elements of ``dtype`` (aliasing them): a structured array, or for a
    plain element type (``float4``, ``float3x3``, ``uint[2]``) an array (count, shape...)."""
    b = raw.view(np.uint8).reshape(-1)
    b = b[: b.size // dtype.itemsize * dtype.itemsize]
    if dtype.subdtype is not None:
        base, shape = dtype.subdtype
        return b.view(base).reshape((-1,) + shape)
    return b.view(dtype)


def _member_dtype(t: T.Type, row_major: bool) -> Any:
    if isinstance(t, T.StructType):
        return element_dtype(t, row_major)
    if isinstance(t, T.ArrayType):
        assert t.size is not None
        return np.dtype((np.dtype(_member_dtype(t.element, row_major)), (t.size,)))
    base = _scalar_dtype(t)
    if isinstance(t, T.VectorType):
        return np.dtype((base, (t.size,)))
    if isinstance(t, T.MatrixType):
        return np.dtype((base, (t.rows, t.cols) if row_major else (t.cols, t.rows)))
    return base


def _members(t: T.StructType, row_major: bool) -> list[tuple[str, T.Type, bool]]:
    return [(m.name, m.type, m.row_major) for m in structured_layout(t, row_major).members]


def _parts(arr: np.ndarray, t: T.Type | None, row_major: bool) -> list[tuple[str, T.Type | None, bool]]:
    """The members of a struct record (from its type, or from the dtype when ``t`` is None)."""
    if isinstance(t, T.StructType):
        return _members(t, row_major)
    return [(f, None, False) for f in arr.dtype.names or ()]


def read_element(arr: np.ndarray, t: T.Type | None, row_major: bool = False) -> Any:
    """Records (any leading shape) -> the runtime value.  ``t`` None reads what the dtype
    says (struct members by name, no matrix or bool conversion)."""
    while isinstance(t, T.ArrayType):      # the array axis stays right after the lane axis
        t = t.element
    if arr.dtype.names:
        return {"m_" + n: read_element(arr[n], ft, rm) for n, ft, rm in _parts(arr, t, row_major)}
    if isinstance(t, T.MatrixType) and not row_major:
        arr = np.swapaxes(arr, -1, -2)
    if t is not None and T.scalar_kind(t) is T.ScalarKind.BOOL:
        return arr != 0
    return arr


def write_element(arr: np.ndarray, idx: np.ndarray, value: Any, t: T.Type | None,
                  act: np.ndarray, row_major: bool = False) -> None:
    """``arr[idx] = value[act]`` member by member: ``value`` is per lane (or uniform), ``act``
    selects the writing lanes and ``idx`` their elements; the last lane wins on repeats."""
    while isinstance(t, T.ArrayType):
        t = t.element
    if arr.dtype.names:
        for n, ft, rm in _parts(arr, t, row_major):
            write_element(arr[n], idx, value["m_" + n], ft, act, rm)
        return
    v = lanes(value, act.shape[0], arr.ndim - 1)
    if isinstance(t, T.MatrixType) and not row_major:
        v = np.swapaxes(v, -1, -2)
    ordered_store(arr, idx, v[act].astype(arr.dtype))
