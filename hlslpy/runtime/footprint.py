"""Texture-read footprints for the debugger: which texels a traced Sample/Load touched.

The traced variant of generated code reports every texture read (``Recorder.fetch``); this
module recomputes, for the few recorded lanes only, what the sampler did: the coordinates,
the LOD (computed from the derivatives or given, then biased and clamped, D3D11.3 §7.18.11),
the mip levels with their weights (§7.18.10), and every texel with its filter weight
(§7.18.7-7.18.9, §7.18.12 for cube corners), using the sampling engine's own steps so the
footprint is exactly the one the filtered result came from.  The result itself is the value
the shader received.  The recorder takes each read's recorded lanes as it happens
(:func:`gather`) and computes the footprints when the trace is read (:func:`resolve`), reads of
the same texture, sampler and method together: every step is per lane, so batching changes no
bit, and a shader with many reads pays a few vectorized passes.  Normal (untraced) runs never
come here.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import sampling as S
from .resources import Sampler, TextureView
from .tracer import recorded_lanes

F32 = np.float32

#: argument names after (c, m) of each traced method, as runtime/resources.TextureView takes them
_ARGS = {
    "Sample": ("sampler", "coords", "offset", "clamp"),
    "SampleBias": ("sampler", "coords", "bias", "offset", "clamp"),
    "SampleGrad": ("sampler", "coords", "ddx", "ddy", "offset", "clamp"),
    "SampleLevel": ("sampler", "coords", "lod", "offset"),
    "SampleCmp": ("sampler", "coords", "ref", "offset", "clamp"),
    "SampleCmpLevelZero": ("sampler", "coords", "ref", "offset"),
    "Load": ("location", "sample_or_offset", "offset"),
    "load": ("location",),
}


@dataclass
class Texel:
    """One texel a read used: array slice (cube: face, cubes x 6 + face), mip, address, weight."""

    slice: int
    mip: int
    x: int
    y: int
    z: int
    weight: float
    border: bool = False            # off the texture: the sampler's border colour was used


@dataclass
class LaneFetch:
    """What one lane's read did."""

    coords: list[float] | list[int]
    result: list[float] | float
    lod: float | None = None         # LOD from derivatives (or SampleLevel's), before bias/clamps
    clamped_lod: float | None = None  # after MipLODBias, srcLODBias and MinLOD/MaxLOD
    mips: list[tuple[int, float]] = field(default_factory=list)   # (level, weight)
    texels: list[Texel] = field(default_factory=list)
    probes: int = 1                  # anisotropic filtering: probes along the line of anisotropy
    out_of_bounds: bool = False      # Load outside the resource: 0 (§5.3.3 / 22.4.6)

    def to_json(self) -> dict[str, Any]:
        return {"coords": self.coords, "result": self.result, "lod": self.lod,
                "clamped_lod": self.clamped_lod, "mips": [list(m) for m in self.mips],
                "texels": [vars(t).copy() for t in self.texels], "probes": self.probes,
                "out_of_bounds": self.out_of_bounds}


@dataclass
class TextureFetch:
    """A texture read of a traced statement: the method, the view and one LaneFetch per
    recorded lane (None where the lane was inactive)."""

    method: str
    texture: str
    dimension: str
    filter: str | None
    lanes: list[LaneFetch | None]

    def to_json(self) -> dict[str, Any]:
        return {"method": self.method, "texture": self.texture, "dimension": self.dimension,
                "filter": self.filter, "lanes": [None if f is None else f.to_json() for f in self.lanes]}


def _at(v: Any, rank: int, lanes: np.ndarray) -> np.ndarray | None:
    """The recorded lanes of a runtime value (uniform when ``ndim == rank``), lane-first."""
    return None if v is None else recorded_lanes(v, rank, lanes)


def _floats(a: np.ndarray) -> Any:
    return [float(x) for x in np.asarray(a, np.float64).reshape(-1)] if np.ndim(a) else float(a)


@dataclass
class PendingFetch:
    """A read's recorded lanes, taken when the shader made it; its footprint is computed later,
    together with the other reads of the run that share texture, sampler and method
    (:func:`resolve`): one pass of the sampling engine's steps over all their lanes instead of
    one per read (SSAO's 16 taps of a kernel cost one)."""

    fetch: TextureFetch              # lanes filled in by resolve()
    tex: Any = None
    desc: Any = None
    active: np.ndarray | None = None
    result: np.ndarray | None = None
    data: dict[str, np.ndarray | None] = field(default_factory=dict)   # lane-first, recorded lanes

    def key(self) -> tuple:
        """Reads with equal keys are resolved in one batch."""
        shapes = tuple((k, None if v is None else (v.shape[1:], v.dtype.str)) for k, v in self.data.items())
        return id(self.tex), id(self.desc), self.fetch.method, shapes


def gather(view: Any, method: str, args: tuple, result: Any, lanes: np.ndarray,
           active: np.ndarray, *, quads: bool) -> PendingFetch:
    """The recorded lanes of ``view.hlsl_<method>(c, m, *args)``: coordinates, derivatives (quad
    differences of the run's coordinates, as the sampler takes them), offsets, LOD arguments."""
    if not isinstance(view, TextureView):
        return PendingFetch(TextureFetch(method, getattr(view, "name", "?"), "?", None, [None] * len(lanes)))
    tex = view.data
    named = dict(zip(_ARGS[method], args, strict=False))
    base = S._BASE_DIMS[tex.dimension]
    coord_rank = 0 if view._coord_count() == 1 else 1
    sampler = named.get("sampler")
    desc = sampler.desc if isinstance(sampler, Sampler) else sampler
    res = _at(result, 1 if method not in ("SampleCmp", "SampleCmpLevelZero") else 0, lanes)
    data: dict[str, np.ndarray | None]
    if method in ("Load", "load"):
        loc_rank = 0 if (method == "load" and tex.dimension == "1d" and not tex.is_array) else 1
        data = {"location": _at(named["location"], loc_rank, lanes), "sample": None, "offset": None}
        if method == "Load" and tex.dimension == "2dms":     # Load(location, sample[, offset])
            data["sample"] = _at(named.get("sample_or_offset"), 0, lanes)
            data["offset"] = _at(named.get("offset"), 1, lanes)
        elif method == "Load":
            data["offset"] = _at(named.get("sample_or_offset"), 0 if base == 1 else 1, lanes)
    else:
        coords = _at(named["coords"], coord_rank, lanes)
        data = {"coords": coords, "ddx": None, "ddy": None}
        if method in ("Sample", "SampleBias", "SampleCmp"):
            full = np.asarray(named["coords"])
            if full.ndim > coord_rank and quads:
                dx, dy = S.quad_derivatives(full)
                data["ddx"], data["ddy"] = np.array(dx[lanes]), np.array(dy[lanes])
            else:
                data["ddx"] = data["ddy"] = np.zeros_like(coords)
        elif method == "SampleGrad":
            d_rank = 0 if base == 1 else 1
            data["ddx"], data["ddy"] = _at(named["ddx"], d_rank, lanes), _at(named["ddy"], d_rank, lanes)
        data["offset"] = _at(named.get("offset"), 0 if base == 1 else 1, lanes)
        data["lod"] = _at(named.get("lod"), 0, lanes) if method == "SampleLevel" else None
        data["bias"] = _at(named.get("bias"), 0, lanes)
        data["clamp"] = _at(named.get("clamp"), 0, lanes)
    fetch = TextureFetch(method, view.name, tex.dimension, None if desc is None else desc.filter.name, [])
    return PendingFetch(fetch, tex, desc, np.asarray(active, bool), res, data)


def resolve(reads: list[PendingFetch]) -> None:
    """Fill in the footprints of ``reads`` (see :class:`PendingFetch`), batched by key."""
    groups: dict[tuple, list[PendingFetch]] = {}
    for r in reads:
        if r.tex is not None:
            groups.setdefault(r.key(), []).append(r)
    for group in groups.values():
        first = group[0]
        data = {k: None if v is None else np.concatenate([r.data[k] for r in group])
                for k, v in first.data.items()}
        if first.fetch.method in ("Load", "load"):
            per = _loads(first.tex, first.fetch.method, data)
        else:
            per = _samples(first.tex, first.desc, first.fetch.method, data)
        at = 0
        for r in group:
            assert r.active is not None
            n = len(r.active)
            lanes: list[LaneFetch | None] = []
            for k in range(n):
                f = per[at + k]
                if not bool(r.active[k]) or f is None:
                    lanes.append(None)
                    continue
                f.result = _floats(r.result[k]) if r.result is not None else []
                lanes.append(f)
            r.fetch.lanes = lanes
            at += n


def footprint(view: Any, method: str, args: tuple, result: Any, lanes: np.ndarray,
              active: np.ndarray, *, quads: bool) -> TextureFetch:
    """The footprint of ``view.hlsl_<method>(c, m, *args)`` for the recorded ``lanes``."""
    read = gather(view, method, args, result, lanes, active, quads=quads)
    resolve([read])
    return read.fetch


def _texel_of(tex: S.TextureData, idx: np.ndarray) -> tuple[np.ndarray, ...]:
    """Flat texel index (a column of TextureData._planes) -> (slice, mip, x, y, z)."""
    flat = tex._base.reshape(-1)
    order = np.argsort(flat, kind="stable")
    sub = order[np.searchsorted(flat[order], idx, side="right") - 1]
    sl, mip = np.divmod(sub, tex._base.shape[1])
    local = idx - flat[sub]
    w = tex._dims[mip, 0]
    h = tex._dims[mip, 1]
    return sl, mip, local % w, (local // w) % h, local // (w * h)


def _samples(tex: S.TextureData, desc: Any, method: str, data: dict[str, np.ndarray | None]
             ) -> list[LaneFetch | None]:
    """Sample* footprints: the same _prepare / LOD / mip selection / taps as sampling._run."""
    coords = data["coords"]
    assert coords is not None
    n = len(coords)
    explicit = method in ("SampleLevel", "SampleCmpLevelZero")
    lod_arg = data["lod"] if method == "SampleLevel" else (
        np.zeros(n, F32) if method == "SampleCmpLevelZero" else None)
    prep = S._prepare(tex, coords, method, offset=data["offset"],
                      ddx=None if explicit else data["ddx"], ddy=None if explicit else data["ddy"],
                      lod=lod_arg, bias=data["bias"], min_lod_clamp=data["clamp"])
    lod = S._lod_inputs(tex, desc, prep, method, explicit)
    _biased, clamped = S._clamp_lod(desc, lod.lod, prep.extra.get("bias"), prep.extra.get("min_lod_clamp"))
    f = desc.filter
    if f.is_anisotropic:
        min_f = mag_f = mip_f = S.FilterType.LINEAR
    else:
        min_f, mag_f, mip_f = f.min_filter, f.mag_filter, f.mip_filter
    if min_f == mag_f:
        linear: bool | np.ndarray = min_f == S.FilterType.LINEAR
    else:
        linear = np.where(_biased <= 0, mag_f == S.FilterType.LINEAR, min_f == S.FilterType.LINEAR)
    mips = S._select_mips(clamped, tex.mip_count, mip_f == S.FilterType.LINEAR)
    count = np.ones(n, np.int64)
    sites = [(prep.site, F32(1), np.ones(n, bool))]
    if lod.ratio is not None:
        count = np.clip(np.ceil(lod.ratio - F32(1.0 / 64)), 1, max(1, desc.max_anisotropy)).astype(np.int64)
        if count.max() > 1:
            assert lod.direction is not None and lod.major is not None
            scale = np.array([tex.width, tex.height], F32)
            step = (lod.direction * lod.major[:, None] / scale).astype(F32)
            sites = []
            for i in range(int(count.max())):
                frac = ((F32(i) + F32(0.5)) / count.astype(F32) - F32(0.5)).astype(F32)
                moved = prep.site._replace(coords=(prep.site.coords + frac[:, None] * step).astype(F32))
                sites.append((moved, None, count > i))
    per: list[LaneFetch] = [LaneFetch(_floats(coords[k]), [], float(lod.lod[k]), float(clamped[k]),
                                      probes=int(count[k])) for k in range(n)]
    idx, weight, border = [], [], []                  # per tap: (n,) each, in the filter's order
    for level, w_level in mips:
        wl = np.ones(n, F32) if w_level is None else np.asarray(w_level, F32)
        for k in range(n):
            if wl[k] > 0:
                per[k].mips.append((int(level[k]), float(wl[k])))
        for site, _w, probe_on in sites:
            for tap in S._level_taps(tex, desc, site, level, linear):
                w = (np.ones(n, F32) if tap.weight is None else tap.weight) * wl / count.astype(F32)
                idx.append(np.asarray(tap.idx, np.int64))
                weight.append(np.where(probe_on, w, F32(0)))
                border.append(np.zeros(n, bool) if tap.border is None else np.asarray(tap.border))
    if idx:
        where = _texel_of(tex, np.stack(idx))             # each (taps, n)
        w_all, b_all = np.stack(weight), np.stack(border)
        for k in range(n):
            for t in np.flatnonzero(w_all[:, k] > 0):
                per[k].texels.append(Texel(*(int(a[t, k]) for a in where), float(w_all[t, k]),
                                           bool(b_all[t, k])))
    return per


def _loads(tex: S.TextureData, method: str, data: dict[str, np.ndarray | None]) -> list[LaneFetch | None]:
    """Load / ``t[i]``: one texel at an integer address (22.4.6), or out of bounds."""
    loc = np.asarray(data["location"]).astype(np.int64)
    n = len(loc)
    base = S._BASE_DIMS[tex.dimension]
    loc = loc.reshape(n, -1)
    off = data["offset"]
    if method == "load":
        xyz, mip = loc[:, :base], np.zeros(n, np.int64)
        sl = loc[:, base] if loc.shape[1] > base else np.zeros(n, np.int64)
    elif tex.dimension == "2dms":            # Load(location, sample[, offset]): z is the sample
        smp = data["sample"]
        xyz = np.concatenate([loc[:, :base], np.asarray(smp if smp is not None else np.zeros(n), np.int64)
                              .reshape(n, 1)], axis=1)
        mip = np.zeros(n, np.int64)
        sl = loc[:, base] if loc.shape[1] > base else np.zeros(n, np.int64)
        if off is not None:
            off = np.concatenate([np.asarray(off, np.int64).reshape(n, -1), np.zeros((n, 1), np.int64)], axis=1)
    else:
        xyz, mip = loc[:, :base], loc[:, -1]
        sl = loc[:, base] if loc.shape[1] > base + 1 else np.zeros(n, np.int64)
    if off is not None:
        xyz = xyz + np.asarray(off, np.int64).reshape(n, -1)
    out: list[LaneFetch | None] = []
    for k in range(n):
        m = int(mip[k])
        ok = 0 <= m < tex.mip_count and 0 <= int(sl[k]) < tex.slice_count
        dims = tex._dims[m] if ok else (0, 0, 0)
        a = ([int(v) for v in xyz[k]] + [0, 0, 0])[:3]
        ok = ok and all(0 <= a[i] < int(dims[i]) for i in range(xyz.shape[1]))
        f = LaneFetch([int(v) for v in loc[k]], [], lod=None, clamped_lod=None, out_of_bounds=not ok)
        if ok:
            f.mips = [(m, 1.0)]
            f.texels = [Texel(int(sl[k]), m, a[0], a[1], a[2], 1.0)]
        out.append(f)
    return out
