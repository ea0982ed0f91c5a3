"""What generated shader code stands on: lane masks, masked stores, indexing, the run context.

Generated code never loops over lanes.  Every statement runs for all lanes at once under an
*active mask*: ``None`` means "every lane of this run is active" (the common, fast case: stores
are plain assignments), otherwise a bool array ``(N,)``.  A masked store keeps the old value in
inactive lanes (``np.where``).  Values follow docs/architecture.md: ``lanes + type_shape``
arrays, uniform values without the lane axis, structs as dicts of values.

``rank`` arguments give the number of type dims of a value (0 scalar, 1 vector, 2 matrix;
arrays add one per dimension) — shapes alone cannot tell a lane axis from a component axis.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import ops
from .errors import RuntimeShaderError

Mask = np.ndarray | None

DTYPES = {"f": np.float32, "d": np.float64, "i": np.int32, "u": np.uint32, "b": np.bool_}


@dataclass
class Context:
    """Per-run state shared by all functions of one shader invocation batch."""

    n: int                                    # number of lanes
    g: dict[str, Any] = field(default_factory=dict)   # globals by mangled name
    quads: bool = False                       # lanes form 2x2 quads (pixel shaders)
    loop_limit: int = 65536
    discarded: np.ndarray | None = None       # lanes that executed discard / clip
    tracer: Any = None
    spans: list[Any] = field(default_factory=list)
    stream: Any = None                        # geometry-shader output collector
    resources: dict[str, Any] = field(default_factory=dict)
    group: Any = None                         # compute: each lane's thread-group index
    groups: int = 1                           # compute: thread groups in this run
    #: pixel shaders: lanes that are real invocations (None: all).  Helper lanes and lanes that
    #: failed an early depth/stencil test run for derivatives only; their UAV accesses are
    #: ignored and their immediate atomics return 0 (D3D11.3 16.12.2, 16.13).
    live: np.ndarray | None = None
    #: pixel history: each lane's fragment key when it is an invocation at the watched pixel,
    #: else -1 (None: no pixel is watched).  UAV recorders attribute accesses by it.
    watch: np.ndarray | None = None

    def nolanes(self) -> np.ndarray:
        return np.zeros(self.n, dtype=bool)


# ------------------------------------------------------------------ masks

def _cond(t: Any) -> np.ndarray:
    t = np.asarray(t)
    return t if t.dtype == np.bool_ else t != 0


def m_and(c: Context, m: Mask, t: Any) -> np.ndarray | None:
    """Lanes active in ``m`` for which the (scalar, per lane) condition ``t`` holds."""
    t = _cond(t)
    if t.ndim == 0:
        if bool(t):
            return m
        return c.nolanes()
    if m is None:
        return None if t.size and t.all() else t.copy()
    return m & t


def m_andnot(c: Context, m: Mask, t: Any) -> np.ndarray | None:
    return m_and(c, m, ~_cond(t))


def m_or(a: Mask, b: Mask) -> np.ndarray | None:
    if a is None or b is None:
        return None
    r = a | b
    return None if r.size and r.all() else r    # an empty run never becomes "all lanes"


def live(m: Mask) -> bool:
    """Does any lane run?  (A branch that no lane takes is skipped.)"""
    return m is None or bool(m.any())


def active(c: Context, m: Mask) -> np.ndarray:
    """The mask as a bool array (``None`` -> all lanes)."""
    return np.ones(c.n, dtype=bool) if m is None else m


def count(m: Mask, c: Context) -> int:
    return c.n if m is None else int(m.sum())


# ------------------------------------------------------------------ values

def zeros(c: Context, shape: tuple[int, ...], dt: str) -> np.ndarray:
    return np.zeros((c.n,) + shape, dtype=DTYPES[dt])


def lanes(c: Context, x: Any, rank: int) -> Any:
    """``x`` with a lane axis (a private copy, safe to update in place)."""
    if isinstance(x, dict):
        return {k: lanes(c, v[0], v[1]) if isinstance(v, tuple) else v for k, v in x.items()}
    x = np.asarray(x)
    if x.ndim == rank:
        return np.array(np.broadcast_to(x, (c.n,) + x.shape))
    return x


def _expand_mask(m: np.ndarray, ndim: int) -> np.ndarray:
    return m.reshape(m.shape + (1,) * (ndim - 1))


def put(c: Context, old: Any, new: Any, m: Mask, rank: int) -> np.ndarray:
    """Store ``new`` into a variable under mask ``m`` (numeric values)."""
    new = np.asarray(new)
    if m is None:
        if new.ndim == rank:  # uniform: give it lanes
            return np.array(np.broadcast_to(new, (c.n,) + new.shape))
        return new
    if old is None:
        old = np.zeros((c.n,) + new.shape[new.ndim - rank:], dtype=new.dtype)
    old = np.asarray(old)
    shape = (c.n,) + old.shape[old.ndim - rank:]
    if new.dtype != old.dtype:
        new = new.astype(old.dtype)
    return np.where(_expand_mask(m, len(shape)), new, old)


def put_agg(c: Context, old: Any, new: Any, m: Mask, tinfo: Any) -> Any:
    """Masked store of a struct (dict) or array value; ``tinfo`` gives each leaf's rank."""
    if isinstance(tinfo, dict):
        return {k: put_agg(c, None if old is None else old[k], new[k], m, tinfo[k]) for k in tinfo}
    return put(c, old, np.array(new) if isinstance(new, np.ndarray) else new, m, tinfo)


def own(c: Context, x: Any, tinfo: Any) -> Any:
    """A private full-lane copy of an array variable.

    The code generator calls it where an array variable gets its value (its declaration, or
    function entry for a parameter) when the variable is only ever used through ``a[i]``;
    ``put_index(..., own=True)`` then updates that copy in place instead of copying the
    whole array for every element store (insertion sorts over local arrays).
    """
    if isinstance(x, dict):
        return {k: own(c, x[k], tinfo[k] if isinstance(tinfo, dict) else tinfo) for k in x}
    x = np.asarray(x)
    if x.ndim == tinfo:
        return np.array(np.broadcast_to(x, (c.n,) + x.shape))
    return np.array(x)


def copy(x: Any) -> Any:
    """A deep copy of an aggregate value (HLSL arrays and structs are values)."""
    if isinstance(x, dict):
        return {k: copy(v) for k, v in x.items()}
    return np.array(x)


def const_lanes(x: Any) -> Any:
    return x


# ------------------------------------------------------------------ components and indexing

def swz(x: Any, comps: tuple[int, ...]) -> np.ndarray:
    """Read a swizzle: ``v.zyx`` -> components (2, 1, 0); one component gives a scalar."""
    x = np.asarray(x)
    if len(comps) == 1:
        return x[..., comps[0]]
    return x[..., list(comps)]


def sswz(x: Any, n: int) -> np.ndarray:
    """Swizzle of a scalar: ``s.xxx`` replicates it."""
    x = np.asarray(x)
    return x if n == 1 else np.repeat(x[..., None], n, axis=-1)


def put_swz(c: Context, old: Any, new: Any, comps: tuple[int, ...], m: Mask) -> np.ndarray:
    """Write ``v.xz = value`` under a mask; returns the new vector."""
    old = lanes(c, old, 1)
    out = np.array(old)
    new = np.asarray(new, dtype=old.dtype)
    if len(comps) == 1:
        new = new[..., None]
    if m is None:
        out[..., list(comps)] = new
        return out
    sel = out[..., list(comps)]
    out[..., list(comps)] = np.where(m[:, None], new, sel)
    return out


def mswz(x: Any, flat: tuple[int, ...]) -> np.ndarray:
    """Matrix swizzle ``m._m01_m10``; ``flat`` holds row*4+col."""
    x = np.asarray(x)
    rows = [f // 4 for f in flat]
    cols = [f % 4 for f in flat]
    if len(flat) == 1:
        return x[..., rows[0], cols[0]]
    return x[..., rows, cols]


def put_mswz(c: Context, old: Any, new: Any, flat: tuple[int, ...], m: Mask) -> np.ndarray:
    old = lanes(c, old, 2)
    out = np.array(old)
    new = np.asarray(new, dtype=old.dtype)
    if len(flat) == 1:
        new = new[..., None]
    rows = [f // 4 for f in flat]
    cols = [f % 4 for f in flat]
    if m is None:
        out[..., rows, cols] = new
    else:
        out[..., rows, cols] = np.where(m[:, None], new, out[..., rows, cols])
    return out


def index(c: Context, arr: Any, i: Any, elem_rank: Any, m: Mask = None) -> Any:
    """``arr[i]`` for an HLSL array, vector or matrix row.

    Out-of-range indices read 0 (deterministic; D3D11 leaves indexable-temp overruns
    undefined).  ``i`` may be uniform or per lane; ``m`` (the active lanes) lets an index
    that is the same on every active lane read one column (what inactive lanes read is
    never observed).
    """
    return _index(c, arr, _same_index(np.asarray(i), m), elem_rank)


def _index(c: Context, arr: Any, i: np.ndarray, elem_rank: Any) -> Any:
    if isinstance(arr, dict):
        return {k: _index(c, v, i, elem_rank[k] if isinstance(elem_rank, dict) else elem_rank)
                for k, v in arr.items()}
    arr = np.asarray(arr)
    varying = arr.ndim == elem_rank + 2
    size = arr.shape[1 if varying else 0]
    if i.ndim == 0:
        k = int(i)
        if not 0 <= k < size:
            shape = (arr.shape[0],) + arr.shape[2:] if varying else arr.shape[1:]
            return np.zeros(shape, dtype=arr.dtype)
        # a copy: an element read must not follow later in-place stores (see own)
        return arr[:, k].copy() if varying else arr[k]
    ii = i.astype(np.int64)
    ok = (ii >= 0) & (ii < size)
    allok = bool(ok.all())
    safe = ii if allok else np.where(ok, ii, 0)
    if varying:
        n = arr.shape[0]
        flat = arr.reshape((n * size,) + arr.shape[2:])
        out = flat.take(np.arange(n) * size + safe, axis=0)
    else:
        out = arr.take(safe, axis=0)
    if not allok:
        out = np.where(_expand_mask(ok, out.ndim), out, np.zeros((), dtype=out.dtype))
    return out


def _same_index(i: np.ndarray, m: Mask) -> np.ndarray:
    """A per-lane index that holds the same value on every active lane as that one value (a
    loop counter that became per-lane under a mask): one column instead of a gather."""
    if i.ndim != 1 or not i.size:
        return i
    if m is None:
        return i[0] if (i == i[0]).all() else i
    first = int(np.argmax(m))
    if not m[first]:
        return i[0]                     # no active lane: any element will do
    return i[first] if not ((i != i[first]) & m).any() else i


def put_index(c: Context, arr: Any, i: Any, new: Any, m: Mask, elem_rank: int,
              own: bool = False) -> Any:
    """``arr[i] = new`` under mask ``m``; returns the updated array.

    The result is a private copy, except with ``own=True`` (the variable holds a private
    full-lane array made by :func:`own`), where the array is updated in place.
    """
    return _put_index(c, arr, _same_index(np.asarray(i), m), new, m, elem_rank, own)


def _put_index(c: Context, arr: Any, i: np.ndarray, new: Any, m: Mask, elem_rank: Any,
               own: bool) -> Any:
    if isinstance(arr, dict):
        return {k: _put_index(c, arr[k], i, new[k], m,
                              elem_rank[k] if isinstance(elem_rank, dict) else elem_rank, own)
                for k in arr}
    if (own and isinstance(arr, np.ndarray) and arr.ndim == elem_rank + 2 and arr.shape[0] == c.n
            and arr.flags.writeable):
        out = arr
    else:
        out = np.array(lanes(c, arr, elem_rank + 1))
    new = np.asarray(new, dtype=out.dtype)
    size = out.shape[1]
    if i.ndim == 0:
        k = int(i)
        if not 0 <= k < size:
            return out
        dst = out[:, k]
        if m is None:
            dst[...] = new
        else:
            np.copyto(dst, np.broadcast_to(new, dst.shape), where=_expand_mask(m, dst.ndim))
        return out
    ii = np.broadcast_to(i.astype(np.int64), (c.n,))
    act = active(c, m) & (ii >= 0) & (ii < size)
    sel = np.flatnonzero(act)
    if not sel.size:
        return out
    newl = np.broadcast_to(new, (c.n,) + out.shape[2:])
    out = np.ascontiguousarray(out)
    flat = out.reshape((c.n * size,) + out.shape[2:])      # a view of out
    flat[sel * size + ii[sel]] = newl[sel]
    return out


def vindex(c: Context, v: Any, i: Any) -> np.ndarray:
    """``v[i]`` on a vector (component by per-lane index); out of range reads 0."""
    v = np.asarray(v)
    i = np.asarray(i).astype(np.int64)
    k = v.shape[-1]
    safe = np.clip(i, 0, k - 1)
    if i.ndim == 0:
        return v[..., int(safe)] if 0 <= int(i) < k else np.zeros(v.shape[:-1], v.dtype)
    out = np.take_along_axis(v, safe[..., None] if v.ndim > 1 else safe, axis=-1)[..., 0] \
        if v.ndim > 1 else v[safe]
    ok = (i >= 0) & (i < k)
    return np.where(ok, out, np.zeros((), v.dtype))


def put_vindex(c: Context, v: Any, i: Any, new: Any, m: Mask) -> np.ndarray:
    v = lanes(c, v, 1)
    out = np.array(v)
    i = np.broadcast_to(np.asarray(i).astype(np.int64), (c.n,))
    k = out.shape[-1]
    act = active(c, m)
    act = act & (i >= 0) & (i < k)
    newl = np.broadcast_to(np.asarray(new, out.dtype), (c.n,))
    rows = np.arange(c.n)
    out[rows[act], i[act]] = newl[act]
    return out


def mrow(c: Context, mat: Any, i: Any) -> np.ndarray:
    """``m[i]``: row i of a matrix."""
    mat = np.asarray(mat)
    i = np.asarray(i).astype(np.int64)
    if i.ndim == 0:
        r = int(i)
        if 0 <= r < mat.shape[-2]:
            return mat[..., r, :]
        return np.zeros(mat.shape[:-2] + mat.shape[-1:], mat.dtype)
    if mat.ndim == 2:
        safe = np.clip(i, 0, mat.shape[0] - 1)
        out = mat[safe]
    else:
        safe = np.clip(i, 0, mat.shape[-2] - 1)
        out = mat[np.arange(mat.shape[0]), safe]
    ok = (i >= 0) & (i < mat.shape[-2])
    return np.where(ok[:, None], out, np.zeros((), mat.dtype))


def put_mrow(c: Context, mat: Any, i: Any, new: Any, m: Mask) -> np.ndarray:
    mat = lanes(c, mat, 2)
    out = np.array(mat)
    i = np.broadcast_to(np.asarray(i).astype(np.int64), (c.n,))
    act = active(c, m)
    act = act & (i >= 0) & (i < out.shape[-2])
    newl = np.broadcast_to(np.asarray(new, out.dtype), (c.n, out.shape[-1]))
    rows = np.arange(c.n)
    out[rows[act], i[act]] = newl[act]
    return out


# ------------------------------------------------------------------ building values

def build(parts: list[Any], ranks: list[int], shape: tuple[int, ...], dt: str) -> np.ndarray:
    """Concatenate the components of ``parts`` (each of the given rank) into one value of
    ``shape`` (a constructor like ``float4(v.xy, 0, 1)`` or a flattened initializer list)."""
    flat = []
    for p, r in zip(parts, ranks, strict=True):
        p = np.asarray(p)
        lane_shape = p.shape[:p.ndim - r]
        flat.append(p.reshape(lane_shape + (-1,)) if r else p[..., None])
    lane = np.broadcast_shapes(*[f.shape[:-1] for f in flat])
    flat = [np.broadcast_to(f, lane + f.shape[-1:]) for f in flat]
    out = np.concatenate(flat, axis=-1).astype(DTYPES[dt], copy=False)
    return out.reshape(lane + shape) if shape else out[..., 0]


def stack(parts: list[Any], elem_rank: int) -> Any:
    """An HLSL array value from its elements (initializer list of vectors, structs...)."""
    if parts and isinstance(parts[0], dict):
        return {k: stack([p[k] for p in parts], elem_rank[k] if isinstance(elem_rank, dict) else elem_rank)
                for k in parts[0]}
    arrs = [np.asarray(p) for p in parts]
    varying = any(a.ndim > elem_rank for a in arrs)
    if varying:
        n = max(a.shape[0] for a in arrs if a.ndim > elem_rank)
        arrs = [a if a.ndim > elem_rank else np.broadcast_to(a, (n,) + a.shape) for a in arrs]
        return np.stack(arrs, axis=1)
    return np.stack(arrs, axis=0)


def cast_struct(value: Any, sinfo: Any) -> Any:
    """``(S)0``: every member of struct S gets the scalar, converted to its type."""
    if isinstance(sinfo, dict):
        return {k: cast_struct(value, t) for k, t in sinfo.items()}
    shape, dt = sinfo
    v = ops.convert(np.asarray(value), _CONV[dt])
    return np.broadcast_to(v[(...,) + (None,) * len(shape)], v.shape + tuple(shape)).copy()


_CONV = {"f": "float", "d": "double", "i": "int", "u": "uint", "b": "bool"}
INF = float("inf")
NAN = float("nan")


def scalar(v: Any, dt: str) -> Any:
    """A literal as a numpy scalar of its HLSL type (0-d: uniform)."""
    if dt in ("i", "u"):
        return np.asarray(v, dtype=np.int64).astype(DTYPES[dt])[()]
    return DTYPES[dt](v)


def split(result: Any) -> tuple[Any, tuple[Any, ...]]:
    """``(ret, out1, out2, ...)`` from a call with out parameters -> (ret, (outs...))."""
    return result[0], tuple(result[1:])


def first(x: Any, rank: int) -> Any:
    """The first component (a vector used as a condition)."""
    x = np.asarray(x)
    return x[(...,) + (0,) * rank]


def select_agg(cond: Any, a: Any, b: Any) -> Any:
    """``cond ? a : b`` for structs: member by member, per lane."""
    if isinstance(a, dict):
        return {k: select_agg(cond, a[k], b[k]) for k in a}
    a, b, cnd = np.asarray(a), np.asarray(b), np.asarray(cond)
    nd = max(a.ndim, b.ndim)
    return np.where(cnd.reshape(cnd.shape + (1,) * (nd - cnd.ndim)) if cnd.ndim else cnd, a, b)


def loop_limit(c: Context, sid: int, limit: int) -> None:
    span = c.spans[sid] if 0 <= sid < len(c.spans) else None
    where = f"{span.file}({span.line},{span.column}): " if span is not None else ""
    raise RuntimeShaderError(
        f"{where}error: loop ran more than {limit} iterations for some lanes; "
        "is its condition ever false? (raise Shader.loop_limit if the loop is meant to be long)",
        span=span)


def runtime_error(c: Context, sid: int, message: str) -> None:
    span = c.spans[sid] if 0 <= sid < len(c.spans) else None
    where = f"{span.file}({span.line},{span.column}): " if span is not None else ""
    raise RuntimeShaderError(f"{where}error: {message}", span=span)


def discard(c: Context, m: Mask) -> None:
    """Retire the active lanes as discarded (their outputs are dropped by the pipeline)."""
    d = active(c, m)
    c.discarded = d.copy() if c.discarded is None else (c.discarded | d)


def clip_mask(x: Any, rank: int) -> np.ndarray:
    """Lanes whose clip() argument has any component < 0 (NaN does not discard)."""
    x = np.asarray(x)
    neg = x < 0
    for _ in range(rank):
        neg = neg.any(axis=-1)
    return neg


# ------------------------------------------------------------------ compaction

#: Run a region on compacted lanes when at most this fraction of lanes (quads) is active.
COMPACT_FRACTION = 0.25
#: ... and only when the run has at least this many lanes (small runs gain nothing).
COMPACT_MIN_LANES = 1024


class Compactor:
    """Runs a region of code on the active lanes only, then puts the results back.

    When few lanes are active (the edge pixels of FXAA, the few fragments that reach a deep
    loop), gathering them into a dense batch makes the cost follow the active lanes instead of
    the batch size.  Pixel shaders keep whole 2x2 quads together so derivatives stay right.
    """

    def __init__(self, c: Context, m: np.ndarray, idx: np.ndarray):
        self.outer = c
        self.idx = idx
        self.c = Context(n=len(idx), g=c.g, quads=c.quads, loop_limit=c.loop_limit, spans=c.spans,
                         tracer=None, stream=c.stream, resources=c.resources,
                         live=None if c.live is None else c.live[idx],
                         watch=None if c.watch is None else c.watch[idx])
        self.mask = m[idx]

    def take(self, x: Any, rank: Any) -> Any:
        if isinstance(x, dict):
            return {k: self.take(v, rank[k] if isinstance(rank, dict) else rank) for k, v in x.items()}
        if x is None:
            return None
        a = np.asarray(x)
        if a.ndim > rank:           # per lane
            return a[self.idx]
        return a                    # uniform

    def put(self, old: Any, new: Any, rank: Any) -> Any:
        if isinstance(new, dict):
            return {k: self.put(None if old is None else old.get(k), v, rank[k] if isinstance(rank, dict) else rank)
                    for k, v in new.items()}
        if new is None:
            return old
        b = np.asarray(new)
        if old is None:
            full = np.zeros((self.outer.n,) + b.shape[1:] if b.ndim > rank else (self.outer.n,) + b.shape, b.dtype)
        else:
            o = np.asarray(old)
            full = np.array(o) if o.ndim > rank else np.array(np.broadcast_to(o, (self.outer.n,) + o.shape))
            if full.dtype != b.dtype:
                b = b.astype(full.dtype)
        full[self.idx] = b if b.ndim > rank else np.broadcast_to(b, (len(self.idx),) + b.shape)
        return full

    def take_mask(self, m: Any) -> Any:
        return None if m is None else np.asarray(m)[self.idx]

    def put_mask(self, outer: Any, m: Any) -> np.ndarray:
        """Lanes outside the region keep ``outer`` (their mask before it); inside, the region's."""
        # None is "every lane" (m_or returns None once a mask covers the whole run)
        base = np.ones(self.outer.n, bool) if outer is None else np.array(outer)
        base[self.idx] = True if m is None else m
        return None if base.size and base.all() else base

    def restore(self, m: Any) -> np.ndarray | None:
        full = self.outer.nolanes()
        full[self.idx] = True if m is None else m
        if self.c.discarded is not None:
            d = self.outer.nolanes() if self.outer.discarded is None else self.outer.discarded
            d = np.array(d)
            d[self.idx] |= self.c.discarded
            self.outer.discarded = d
        return None if full.size and full.all() else full


def compactor(c: Context, m: Mask) -> Compactor | None:
    """A Compactor when it pays off (sparse mask, big run, no tracer), else None."""
    if m is None or c.n < COMPACT_MIN_LANES or c.tracer is not None:
        return None
    m = np.ascontiguousarray(m, dtype=bool)
    if c.quads and c.n % 4 == 0:
        q = m.view(np.uint32) != 0                   # a quad's four bools as one word
        k = int(np.count_nonzero(q))
        if k == 0 or k > COMPACT_FRACTION * (c.n // 4):
            return None
        idx = (np.flatnonzero(q)[:, None] * 4 + np.arange(4)).ravel()
    else:
        k = int(np.count_nonzero(m))
        if k == 0 or k > COMPACT_FRACTION * c.n:
            return None
        idx = np.flatnonzero(m)
    return Compactor(c, m, idx)


# ------------------------------------------------------------------ groupshared memory

def gs_alloc(c: Context, sinfo: Any) -> Any:
    """Zeroed groupshared storage, one copy per thread group: (groups,) + the type's shape."""
    if isinstance(sinfo, dict):
        return {k: gs_alloc(c, v) for k, v in sinfo.items()}
    shape, dt = sinfo
    return np.zeros((max(1, c.groups),) + tuple(shape), dtype=DTYPES[dt])


def gs_read(c: Context, store: Any) -> Any:
    """The whole variable as each lane's group sees it."""
    if isinstance(store, dict):
        return {k: gs_read(c, v) for k, v in store.items()}
    return store[c.group]


def gs_index(c: Context, store: Any, i: Any, elem_rank: Any) -> Any:
    """``shared[i]`` for each lane, in its own group's memory (out of range reads 0)."""
    if isinstance(store, dict):
        return {k: gs_index(c, v, i, elem_rank[k] if isinstance(elem_rank, dict) else elem_rank)
                for k, v in store.items()}
    ii = np.broadcast_to(np.asarray(i).astype(np.int64), (c.n,))
    size = store.shape[1]
    ok = (ii >= 0) & (ii < size)
    v = store[c.group, np.where(ok, ii, 0)]
    return np.where(ok.reshape(ok.shape + (1,) * (v.ndim - 1)), v, np.zeros((), v.dtype))


def _ordered(store: np.ndarray, key: tuple[np.ndarray, ...], values: np.ndarray) -> None:
    flat = np.ravel_multi_index(key, store.shape[:len(key)])
    rev = flat[::-1]
    _, first = np.unique(rev, return_index=True)
    keep = len(flat) - 1 - first
    store[tuple(k[keep] for k in key)] = values[keep]


def gs_store(c: Context, store: Any, i: Any, new: Any, m: Mask) -> Any:
    """``shared[i] = new`` for the active lanes in thread order (the last writer wins)."""
    if isinstance(store, dict):
        for k in store:
            gs_store(c, store[k], i, new[k], m)
        return store
    act = active(c, m)
    ii = np.broadcast_to(np.asarray(i).astype(np.int64), (c.n,))
    act = act & (ii >= 0) & (ii < store.shape[1])
    if act.any():
        v = np.broadcast_to(np.asarray(new, store.dtype), (c.n,) + store.shape[2:])
        _ordered(store, (c.group[act], ii[act]), v[act])
    return store


def gs_put(c: Context, store: Any, new: Any, m: Mask) -> Any:
    """Store a whole groupshared variable for the active lanes in thread order."""
    if isinstance(store, dict):
        for k in store:
            gs_put(c, store[k], new[k], m)
        return store
    act = active(c, m)
    if act.any():
        v = np.broadcast_to(np.asarray(new, store.dtype), (c.n,) + store.shape[1:])
        _ordered(store, (c.group[act],), v[act])
    return store


def gs_atomic(c: Context, m: Mask, op: str, store: np.ndarray, i: Any, value: Any, compare: Any) -> np.ndarray:
    """Interlocked* on groupshared memory: serial in thread order within each group."""
    from .uav import serial_atomic

    ii = np.broadcast_to(np.asarray(i).astype(np.int64), (c.n,)) if store.ndim > 1 else np.zeros(c.n, np.int64)
    size = store.shape[1] if store.ndim > 1 else 1
    ok = (ii >= 0) & (ii < size)
    addr = c.group * size + np.where(ok, ii, 0)
    return serial_atomic(store.reshape(-1), addr, active(c, m) & ok, op, value, compare, c.n)
