"""Pixel history: every event of a captured frame that touched one pixel, and why.

``pixel_history(capture, x, y)`` replays the capture once with a recorder installed as
``PipelineState.history``.  Hidden-surface removal then keeps every fragment at (x, y) (the
pixel's quads are shaded; elsewhere it skips what it always skips, which changes no bit), and
the output merger runs twice per chunk: the fragments of other pixels as usual, the fragments at
(x, y) with ``record=True``.  Fragments of different pixels never interact (17: tests and
blending are per pixel), so the split changes no bit.  Around every event that can write
memory the recorder reads the texel at (x, y) of each render-target, depth-stencil and UAV
texture (mip 0, every array slice); an event enters the history when it changed such a texel,
cleared a view covering it, or drew fragments there.

What a fragment shows is what RenderDoc shows: the primitive (SV_PrimitiveID), whether the
shader discarded it, the shader's SV_Target outputs and SV_Depth, the depth test (the
fragment's depth as the test sees it after 17.10 clamping and quantization to the format,
the stored depth, DepthFunc, the outcome), the stencil test (StencilRef, the masks, the face's
StencilFunc, the stored value, the outcome, the op applied and the stored value after, 17.8),
and per render target the blend (17.1, 17.5: source and destination after the format's range
clamp, the four factors, BlendOp/BlendOpAlpha, the blender's result), the write mask (17.15)
and the texel before and after.  Each fragment also lists, in program order, the UAV accesses
its invocation made (hlslpy.debug.uav_history: stores, Interlocked* with the original value,
IncrementCounter/DecrementCounter with the value got, Append/Consume), wherever they land --
the OIT fill's list node far away in a structured buffer as well as its head pointer at the
pixel.  Helper lanes make none (16.12.2); compute dispatches are not attributed to pixels
(a thread has no pixel): a dispatch shows only the UAV texel at the pixel before/after.

JSON form (``PixelHistory.to_json()``, printed by ``hlslpy history --json``)::

    {"pixel": [x, y],
     "events": [{"id": 12, "call": "draw_indexed", "name": "ID3D11DeviceContext::DrawIndexed",
                 "label": "DrawIndexed(36, 0, 0)", "kind": "clear" | "draw" | "dispatch"
                 | "write", "group": [marker, ...],
                 "texels": [{"resource": object id, "slice": 0, "role": "RTV0" | "DSV" | "UAV1"
                             | "texture", "format": "R8G8B8A8_UNORM",
                             "before": texel, "after": texel}, ...],
                 "fragments": [fragment, ...]}, ...]}
    texel    = {"raw": "hex bytes", "color": [r, g, b, a] | null,
                "depth": float | null, "stencil": int | null}
    fragment = {"event": 12, "draw": "DrawIndexed(36, 0, 0)", "primitive": 3, "slice": 0, "front_face": true,
                "discarded": false, "outcome": "written" | "passed" | "depth test failed"
                | "stencil test failed" | "discarded" | "masked",
                "early_depth_stencil": false,
                "shader_out": {"0": [r, g, b, a], ...}, "depth_out": float | null,
                "depth": null | {"func": "LESS", "fragment": float, "stored": float,
                                 "passed": bool, "write": bool, "after": float},
                "stencil": null | {"func": "EQUAL", "face": "front", "ref": 1,
                                   "read_mask": 255, "write_mask": 255, "stored": int,
                                   "passed": bool, "op": "KEEP", "after": int},
                "targets": {"0": {"format": "...", "before": [r, g, b, a],
                                  "after": [r, g, b, a], "written": bool, "write_mask": 15,
                                  "blend": null | {"src": [...], "dest": [...],
                                                   "src_factor": [...], "dest_factor": [...],
                                                   "op": "ADD", "op_alpha": "ADD",
                                                   "src_blend": "SRC_ALPHA", ...,
                                                   "result": [...]}}},
                "uav": [access, ...]}
    access   = {"slot": 2, "view": "fragmentsList" (the shader's name), "uav": view object id,
                "resource": object id, "kind": "store" | "atomic" | "IncrementCounter"
                | "DecrementCounter" | "Append" | "Consume", "op": "Exchange" | "Add" | ... | null,
                "texel": [x, y] | null, "element": int | null, "member": "next" | null,
                "offset": byte offset | null, "value": written value or atomic operand,
                "compare": atomic comparand | null, "before": value there before,
                "after": value left there, "returned": what the shader got back (atomic: the
                original value; counter: its value; Consume: the element), "in_bounds": bool}
    (values: numbers, lists for vectors/matrices, {member: value} for struct elements)

A fragment's depth values are the merger's own: quantized to the depth format and held exactly
(D24: code / (2**24 - 1) as a double), so ``fragment < stored`` is the test that ran; a texel's
``depth`` is what a shader reading the depth buffer sees (float32).  Other numbers are the
float32/uint values the pipeline computed (JSON numbers; NaN and infinities as the strings
"nan", "inf", "-inf"); colours are what a shader reading the texel sees (formats.decode).
Fragments at the pixel: the primitive's covered lane (helper lanes are not fragments).  UAV
loads are not listed (they change nothing); a typed UAV's values are the shader's (decoded).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..pipeline.draw import _subset
from ..pipeline.formats import Format, decode, decode_depth, decode_stencil, format_info
from ..pipeline.output_merger import (
    DepthStencilTarget,
    MergeResult,
    _factor,
    _ftz,
    _register_values,
    blend,
    blend_range,
    early_depth_stencil,
    merge,
    prepare_depth,
)
from ..pipeline.resources import BindFlag, Texture2D
from .capture import Capture, CaptureError, Event, _Decoder, replay
from .uav_history import AccessRecorder, UAVAccess

_F32 = np.float32
_OUTPUTS = BindFlag.RENDER_TARGET | BindFlag.DEPTH_STENCIL | BindFlag.UNORDERED_ACCESS
#: calls that only set state or create objects: no texel can change
_STATE_PREFIXES = ("ia_", "vs_", "ps_", "gs_", "cs_set", "rs_", "om_", "create_", "map", "clear_state")


# --------------------------------------------------------------------------------------------
# the history as data


@dataclass
class Texel:
    """One texel's bytes and what they mean in the view's format."""

    raw: bytes
    color: tuple[float, ...] | None = None
    depth: float | None = None
    stencil: int | None = None

    def to_json(self) -> dict[str, Any]:
        return {"raw": self.raw.hex(), "color": _num(self.color), "depth": _num(self.depth),
                "stencil": self.stencil}


@dataclass
class TexelChange:
    """A texel at the pixel around one event: ``role`` is how the event saw the resource."""

    resource: int
    slice: int
    role: str
    format: str
    before: Texel
    after: Texel

    def to_json(self) -> dict[str, Any]:
        return {"resource": self.resource, "slice": self.slice, "role": self.role,
                "format": self.format, "before": self.before.to_json(),
                "after": self.after.to_json()}


@dataclass
class DepthTest:
    """17.9-17.11: ``fragment DepthFunc stored`` on the quantized values."""

    func: str
    fragment: float
    stored: float
    passed: bool
    write: bool
    after: float


@dataclass
class StencilTest:
    """17.8: ``(ref & read_mask) func (stored & read_mask)``, then ``op`` under write_mask."""

    func: str
    face: str
    ref: int
    read_mask: int
    write_mask: int
    stored: int
    passed: bool
    op: str
    after: int


@dataclass
class BlendInputs:
    """17.1/17.5: the blender's inputs, factors and result for one render target."""

    src_blend: str
    dest_blend: str
    op: str
    src_blend_alpha: str
    dest_blend_alpha: str
    op_alpha: str
    src: tuple[float, ...]
    dest: tuple[float, ...]
    src_factor: tuple[float, ...]
    dest_factor: tuple[float, ...]
    result: tuple[float, ...]


@dataclass
class TargetOutcome:
    """One render target slot for one fragment: the texel before/after and the blend."""

    format: str
    before: tuple[float, ...]
    after: tuple[float, ...]
    written: bool
    write_mask: int
    blend: BlendInputs | None = None


@dataclass
class FragmentOutcome:
    """One fragment of a draw at the pixel, through the output merger."""

    event: int
    draw: str
    primitive: int
    slice: int
    front_face: bool
    discarded: bool
    outcome: str
    early_depth_stencil: bool
    shader_out: dict[int, tuple[Any, ...]]
    depth_out: float | None
    depth: DepthTest | None
    stencil: StencilTest | None
    targets: dict[int, TargetOutcome]
    uav: list[UAVAccess] = field(default_factory=list)

    @property
    def survived(self) -> bool:
        """Passed the depth and stencil tests (and was not discarded or masked)."""
        return self.outcome in ("passed", "written")

    def to_json(self) -> dict[str, Any]:
        d = _plain(self)
        d["shader_out"] = {str(k): _num(v) for k, v in self.shader_out.items()}
        d["targets"] = {str(k): _plain(v) for k, v in self.targets.items()}
        d["uav"] = [a.to_json() for a in self.uav]
        return d


@dataclass
class HistoryEvent:
    """An event that touched the pixel: its texels before/after and its fragments."""

    id: int
    call: str
    name: str
    kind: str
    group: tuple[str, ...]
    args: list[Any] = field(default_factory=list)
    texels: list[TexelChange] = field(default_factory=list)
    fragments: list[FragmentOutcome] = field(default_factory=list)

    @property
    def label(self) -> str:
        """``DrawIndexed(36, 0, 0)``: the call with its plain arguments."""
        return call_label(self.name, self.args)

    def to_json(self) -> dict[str, Any]:
        return {"id": self.id, "call": self.call, "name": self.name, "label": self.label,
                "kind": self.kind, "group": list(self.group), "texels": [t.to_json() for t in self.texels],
                "fragments": [f.to_json() for f in self.fragments]}


@dataclass
class PixelHistory:
    """Every event that touched pixel (x, y), in submission order."""

    x: int
    y: int
    events: list[HistoryEvent]

    def final(self) -> dict[tuple[int, int], Texel]:
        """(resource, slice) -> the texel after the last event that touched it."""
        out: dict[tuple[int, int], Texel] = {}
        for ev in self.events:
            for t in ev.texels:
                out[(t.resource, t.slice)] = t.after
        return out

    @property
    def fragments(self) -> list[FragmentOutcome]:
        return [f for ev in self.events for f in ev.fragments]

    def to_json(self) -> dict[str, Any]:
        return {"pixel": [self.x, self.y], "events": [e.to_json() for e in self.events]}


def call_label(name: str, args: list[Any]) -> str:
    """``DrawIndexed(36, 0, 0)`` from an event's D3D11 name and encoded arguments."""
    return name.split("::")[-1] + "(" + ", ".join(_arg_text(a) for a in args) + ")"


def _arg_text(a: Any) -> str:
    """An encoded capture argument, short: numbers, number lists, ``#7`` for objects."""
    if isinstance(a, dict):
        if "$obj" in a:
            return f"#{a['$obj']}"
        if "$enum" in a:
            return "|".join(n.removeprefix("D3D11_") for n in str(a["name"]).split("|"))
        if "$tuple" in a:
            return _arg_text(a["$tuple"])
        return "..."
    if isinstance(a, list):
        return "(" + ", ".join(_arg_text(x) for x in a) + ")"
    if isinstance(a, float):
        return f"{a:g}"
    return str(a)


def _num(v: Any) -> Any:
    """JSON-safe numbers: NaN and infinities as strings, tuples as lists."""
    if v is None or isinstance(v, bool | int | str):
        return v
    if isinstance(v, tuple | list):
        return [_num(x) for x in v]
    f = float(v)
    if math.isnan(f):
        return "nan"
    if math.isinf(f):
        return "inf" if f > 0 else "-inf"
    return f


def _plain(obj: Any) -> Any:
    if hasattr(obj, "__dataclass_fields__"):
        return {k: _plain(getattr(obj, k)) for k in obj.__dataclass_fields__ if not k.startswith("_")}
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    return _num(obj) if not isinstance(obj, str) else obj


def _vals(a: Any) -> tuple[Any, ...]:
    return tuple(x.item() for x in np.asarray(a).reshape(-1))


# --------------------------------------------------------------------------------------------
# the recorder inside draws (PipelineState.history)


@dataclass
class _Lane:
    """A quad lane at the pixel as the rasterizer made it (helpers included)."""

    key: int
    primitive: int
    covered: bool
    slice: int
    early: dict[str, Any] | None = None
    outcome: FragmentOutcome | None = None


class _DrawRecorder:
    """Sees one draw's fragments at (x, y): the rasterizer's lanes, the early depth/stencil
    test and the output merger (see the module docstring)."""

    def __init__(self, x: int, y: int, event: Event | None = None, uavs: list[Any] | None = None,
                 oid: Any = None):
        self.x, self.y = x, y
        self.event = -1 if event is None else event.id
        self.draw = "" if event is None else call_label(event.name, event.args)
        self.lanes: list[_Lane] = []
        self._by_key: dict[int, _Lane] = {}
        self.access = AccessRecorder(uavs or [], oid or (lambda obj: None))
        self._order = 0

    def rasterized(self, fr: Any, prims: np.ndarray, cov: np.ndarray, order: int,
                   slices: np.ndarray | None = None) -> None:
        self._order = order
        hit = np.argwhere((np.asarray(fr.x) == self.x) & (np.asarray(fr.y) == self.y))
        for q, lane in hit:
            i = 4 * int(q) + int(lane)
            ln = _Lane(order + i, int(prims[q]), bool(cov[i]), 0 if slices is None else int(slices[q]))
            self.lanes.append(ln)
            self._by_key[ln.key] = ln

    def watch(self, fr: Any, shader: Any, resources: dict[str, Any]) -> np.ndarray:
        """The pixel shader is about to run on ``fr`` (the chunk ``rasterized`` saw): each
        lane's fragment key at the pixel, -1 elsewhere (Context.watch); records its UAVs."""
        self.access.attach(shader, resources)
        at = ((np.asarray(fr.x) == self.x) & (np.asarray(fr.y) == self.y)).reshape(-1)
        return np.where(at, self._order + np.arange(at.size), -1)

    def pinned(self, fr: Any, cov: np.ndarray) -> np.ndarray:
        """The lanes at the pixel, covered or helpers: hidden-surface removal must shade their
        quads, so every quad a draw without it runs at the pixel is seen (16.12.2)."""
        return ((np.asarray(fr.x) == self.x) & (np.asarray(fr.y) == self.y)).reshape(-1)

    def _split(self, pf: Any) -> np.ndarray:
        return (pf.x == self.x) & (pf.y == self.y)

    def early_depth_stencil(self, ds: Any, pf: Any, state: Any) -> MergeResult:
        sel = self._split(pf)
        if not sel.any():
            return early_depth_stencil(ds, pf, state)
        rest = early_depth_stencil(ds, _subset(pf, ~sel), state)
        sub = _subset(pf, sel)
        mine = early_depth_stencil(ds, sub, state, record=True)
        for i, key in enumerate(sub.order):
            ln = self._by_key.get(int(key))
            if ln is not None and ln.covered:
                ln.early = _depth_stencil(ds, sub, mine, i, state, use_depth_out=False)
        return _join(len(pf), sel, rest, mine)

    def merge(self, targets: Any, ds: Any, pf: Any, state: Any, *, depth_stencil_done: bool,
              strict: bool) -> MergeResult:
        sel = self._split(pf)
        if not sel.any():
            return merge(targets, ds, pf, state, depth_stencil_done=depth_stencil_done, strict=strict)
        before = [None if t is None else decode(t.format, t.data[self.y, self.x]).astype(np.float64)
                  for t in targets]
        rest = merge(targets, ds, _subset(pf, ~sel), state, depth_stencil_done=depth_stencil_done,
                     strict=strict)
        sub = _subset(pf, sel)
        mine = merge(targets, ds, sub, state, depth_stencil_done=depth_stencil_done, record=True,
                     strict=strict)
        self._outcomes(targets, ds, sub, mine, state, before, depth_stencil_done)
        return _join(len(pf), sel, rest, mine)

    def _outcomes(self, targets: Any, ds: Any, sub: Any, res: MergeResult, state: Any,
                  before: list[np.ndarray | None], early: bool) -> None:
        current = list(before)
        for i, key in enumerate(sub.order):
            ln = self._by_key.get(int(key))
            if ln is None or not ln.covered:
                continue                                    # a helper lane: not a fragment
            early_ok = ln.early is None or ln.early["passed"]
            discarded = early_ok and not bool(sub.covered[i])
            tested = bool(res.tested[i])
            ds_info = ln.early if early else _depth_stencil(ds, sub, res, i, state, True)
            if discarded:
                outcome = "discarded"
            elif not ds_info["tested"]:                # SampleMask (before the shader too)
                outcome = "masked"
            elif not ds_info["passed"]:
                st = ds_info["stencil"]
                outcome = "stencil test failed" if st is not None and not st.passed else "depth test failed"
            elif not tested:                            # SV_Coverage, alpha-to-coverage
                outcome = "masked"
            else:
                outcome = "written" if bool(res.written[i]) else "passed"
            shader_out: dict[int, tuple[Any, ...]] = {}
            if not discarded:
                shader_out = {slot: _vals(c[i]) for slot, c in enumerate(sub.colors) if c is not None}
            tgts: dict[int, TargetOutcome] = {}
            for slot, t in enumerate(targets):
                if t is None:
                    continue
                rtd = state.blend.for_slot(slot)
                wrote = bool(res.color_written[i, slot])
                b = a = current[slot]
                bl = None
                if wrote:
                    b, a = res.color_before[slot][i], res.color_after[slot][i]
                    current[slot] = a
                    src = sub.color(slot)
                    if rtd.blend_enable and src is not None and format_info(t.format).shader_type == "float":
                        src1 = sub.color(1) if state.blend.uses_dual_source else None
                        bl = _blend_inputs(src[i:i + 1], None if src1 is None else src1[i:i + 1],
                                           b, rtd, state, t.format)
                tgts[slot] = TargetOutcome(t.format.dxgi_name, _vals(b), _vals(a), wrote,
                                           int(rtd.render_target_write_mask), bl)
            dout = float(sub.depth_out[i]) if sub.depth_out is not None and not discarded else None
            ln.outcome = FragmentOutcome(
                self.event, self.draw, ln.primitive, ln.slice, bool(sub.front_face[i]), discarded, outcome,
                early, shader_out, dout, ds_info["depth"], ds_info["stencil"], tgts)

    def fragments(self) -> list[FragmentOutcome]:
        self.access.detach()
        out = []
        for ln in self.lanes:
            if ln.outcome is not None:
                ln.outcome.uav = self.access.accesses.get(ln.key, [])
                out.append(ln.outcome)
        return out


def _depth_stencil(ds: Any, fr: Any, res: MergeResult, i: int, state: Any,
                   use_depth_out: bool) -> dict[str, Any]:
    """The depth and stencil tests of fragment ``i`` as the merger ran them (record=True)."""
    desc = state.depth_stencil
    out: dict[str, Any] = {"passed": bool(res.depth_passed[i] and res.stencil_passed[i]),
                           "tested": bool(res.tested[i]), "depth": None, "stencil": None}
    if ds is None or not res.tested[i]:
        return out
    if desc.depth_enable:
        z = fr.depth_out if (use_depth_out and fr.depth_out is not None) else fr.z
        zq = float(prepare_depth(z[i:i + 1], ds.format, state.min_depth, state.max_depth)[0])
        write = bool(res.depth_written[i])
        out["depth"] = DepthTest(desc.depth_func.name, zq, float(res.depth_before[i]),
                                 bool(res.depth_passed[i]), write, float(res.depth_after[i]))
    if desc.stencil_enable and ds.stencil is not None:
        front = bool(fr.front_face[i])
        face = desc.front_face if front else desc.back_face
        sp, dp = bool(res.stencil_passed[i]), bool(res.depth_passed[i])
        op = face.stencil_fail_op if not sp else face.stencil_depth_fail_op if not dp else face.stencil_pass_op
        out["stencil"] = StencilTest(face.stencil_func.name, "front" if front else "back",
                                     int(state.stencil_ref) & 0xFF, int(desc.stencil_read_mask),
                                     int(desc.stencil_write_mask), int(res.stencil_before[i]), sp,
                                     op.name, int(res.stencil_after[i]))
    return out


def _blend_inputs(src: np.ndarray, src1: np.ndarray | None, dest: np.ndarray, rtd: Any,
                  state: Any, fmt: Format) -> BlendInputs:
    """The blender's operands as ``output_merger.blend`` sees them (17.5 range clamp, 3.1
    denormal flush), its factors and its result for one fragment (the merger's own call)."""
    s0 = _register_values(src, "float")
    s1 = None if src1 is None else _register_values(src1, "float")
    d = np.asarray(dest, np.float64).astype(_F32).reshape(1, 4)
    result = blend(s0, d, rtd, state.blend_factor, s1, format=fmt)
    lo, hi = blend_range(fmt)
    with np.errstate(all="ignore"):
        s = _ftz(np.clip(s0, lo, hi))
        s1 = None if s1 is None else _ftz(np.clip(s1, lo, hi))
        bf = _ftz(np.clip(np.asarray(state.blend_factor, _F32), lo, hi))
        d = _ftz(d)
        fs = np.array(_factor(rtd.src_blend, s, d, s1, bf), _F32)
        fd = np.array(_factor(rtd.dest_blend, s, d, s1, bf), _F32)
        fs[:, 3] = _factor(rtd.src_blend_alpha, s, d, s1, bf)[:, 3]
        fd[:, 3] = _factor(rtd.dest_blend_alpha, s, d, s1, bf)[:, 3]
    return BlendInputs(rtd.src_blend.name, rtd.dest_blend.name, rtd.blend_op.name,
                       rtd.src_blend_alpha.name, rtd.dest_blend_alpha.name, rtd.blend_op_alpha.name,
                       _vals(s), _vals(d), _vals(fs), _vals(fd), _vals(result))


def _join(n: int, sel: np.ndarray, rest: MergeResult, mine: MergeResult) -> MergeResult:
    """One MergeResult for all fragments from the two halves of a split merge."""
    out = MergeResult._empty(n, mine.color_written.shape[1], False)
    for name in ("tested", "depth_passed", "stencil_passed", "passed", "depth_written",
                 "stencil_written", "color_written", "written", "layer"):
        a = getattr(out, name)
        a[~sel] = getattr(rest, name)
        a[sel] = getattr(mine, name)
    return out


# --------------------------------------------------------------------------------------------
# the replay: texels around events


class _Observer:
    """Watches a replay (capture.replay's observer): snapshots the pixel's texels around
    every event that can write memory and keeps the events that touched the pixel."""

    def __init__(self, capture: Capture, x: int, y: int):
        self.capture, self.x, self.y = capture, x, y
        self.events: list[HistoryEvent] = []
        self.recorder: _DrawRecorder | None = None
        self._formats: dict[int, Format] = {}          # resource -> the last view format seen
        self._before: dict[tuple[int, int], bytes] | None = None

    def start(self, device: Any, context: Any, objects: dict[int, Any]) -> None:
        self.context, self.objects = context, objects

    def _oid(self, obj: Any) -> int:
        return next(k for k, v in self.objects.items() if v is obj)

    def _oid_or_none(self, obj: Any) -> int | None:
        return next((k for k, v in self.objects.items() if v is obj), None)

    def _textures(self) -> list[tuple[int, Texture2D]]:
        return [(k, v) for k, v in self.objects.items()
                if isinstance(v, Texture2D) and v.bind_flags & _OUTPUTS
                and v.width > self.x and v.height > self.y]

    def _snapshot(self) -> dict[tuple[int, int], bytes]:
        snap = {}
        cache = self.context._depth_cache
        for oid, tex in self._textures():
            for s in range(tex.array_size):
                idx = tex.subresource_index(0, s)
                snap[(oid, s)] = _texel_bytes(tex, idx, cache, self.x, self.y)
        return snap

    def before(self, ev: Event) -> None:
        self._before = None
        if ev.target != "context" or ev.call.startswith(_STATE_PREFIXES):
            return
        self._before = self._snapshot()
        st = self.context.state
        outputs = [*st.render_targets, st.depth_stencil_view]
        if ev.call.startswith("draw") and all(getattr(v, "mip_slice", 0) == 0 for v in outputs):
            # a draw into another mip level: its (x, y) is another texel, which is not followed
            self.recorder = _DrawRecorder(self.x, self.y, ev, list(st.om_uavs), self._oid_or_none)
            st.history = self.recorder

    def after(self, ev: Event) -> None:
        if self._before is None:
            return
        self.context.state.history = None
        rec, self.recorder = self.recorder, None
        after = self._snapshot()
        roles = self._roles(ev)
        changed = [k for k, v in after.items() if self._before.get(k, v) != v]
        frags = rec.fragments() if rec is not None else []
        if not (changed or frags or (ev.call.startswith("clear_") and roles)):
            return
        kind = ("draw" if ev.call.startswith("draw") else "clear" if ev.call.startswith("clear_")
                else "dispatch" if ev.call == "dispatch" else "write")
        hev = HistoryEvent(ev.id, ev.call, ev.name, kind, ev.group, list(ev.args), fragments=frags)
        keys = [k for k in roles if k in after] + [k for k in changed if k not in roles]
        for key in keys:
            role, fmt = roles.get(key, ("texture", self._formats.get(key[0])))
            tex = self.objects[key[0]]
            fmt = fmt or (None if tex.info.is_typeless else tex.format)
            hev.texels.append(TexelChange(key[0], key[1], role, (fmt or tex.format).dxgi_name,
                                          _texel(fmt, self._before.get(key, after[key])),
                                          _texel(fmt, after[key])))
        self.events.append(hev)

    def _roles(self, ev: Event) -> dict[tuple[int, int], tuple[str, Format]]:
        """(resource, slice) -> (how the event sees it, the view format) for the texels the
        event writes through views: the bound outputs of a draw, the view a clear clears."""
        views: list[tuple[str, Any]] = []
        st = self.context.state
        if ev.call.startswith("draw"):
            views = [(f"RTV{i}", v) for i, v in enumerate(st.render_targets) if v is not None]
            if st.depth_stencil_view is not None:
                views.append(("DSV", st.depth_stencil_view))
            views += [(f"UAV{i}", v) for i, v in enumerate(st.om_uavs) if v is not None]
        elif ev.call == "dispatch":
            views = [(f"UAV{i}", v) for i, v in enumerate(st.stages["cs"].unordered_access_views)
                     if v is not None]
        elif ev.call.startswith("clear_") and ev.args:
            view = _Decoder(self.capture, self.objects)(ev.args[0])
            kind = {"clear_render_target_view": "RTV", "clear_depth_stencil_view": "DSV"}.get(ev.call, "UAV")
            views = [(kind, view)]
        out: dict[tuple[int, int], tuple[str, Format]] = {}
        for role, v in views:
            res = getattr(v, "resource", None)
            if not isinstance(res, Texture2D) or getattr(v, "mip_slice", 0) != 0:
                continue
            oid = self._oid(res)
            self._formats[oid] = v.format
            first = getattr(v, "first_array_slice", 0)
            for s in range(first, first + getattr(v, "array_size", 1)):
                out[(oid, s)] = (role, v.format)
        return out


def _texel_bytes(tex: Texture2D, idx: int, cache: dict[Any, Any], x: int, y: int) -> bytes:
    """The texel's bytes; a depth buffer the merger keeps as planes (draw.store_depth) is read
    from them for that one texel instead of re-encoding the whole plane."""
    hit = cache.get((id(tex), idx))
    if hit is not None and hit[0][0] == tex.version:
        t = hit[1]
        one = DepthStencilTarget(t.depth[y:y + 1, x:x + 1],
                                 None if t.stencil is None else t.stencil[y:y + 1, x:x + 1], t.format)
        return one.to_bytes()[0, 0].tobytes()
    return tex.subresources[idx][y, x].tobytes()          # applies deferred depth writes


def _texel(fmt: Format | None, raw: bytes) -> Texel:
    """Decode one texel's bytes for the history (depth formats: depth and stencil)."""
    t = Texel(raw)
    if fmt is None:
        return t
    a = np.frombuffer(raw, np.uint8)
    info = format_info(fmt)
    if fmt in (Format.D16_UNORM, Format.D24_UNORM_S8_UINT, Format.D32_FLOAT, Format.D32_FLOAT_S8X24_UINT):
        t.depth = float(decode_depth(fmt, a[None])[0])
        if info.has_stencil:
            t.stencil = int(decode_stencil(fmt, a[None])[0])
    elif info.codec and not info.is_typeless:
        t.color = _vals(decode(fmt, a[None])[0])
    return t


def _output_sizes(capture: Capture) -> list[tuple[int, int]]:
    """(width, height) of each output texture (render target, depth-stencil, UAV) the capture
    creates, read from the recorded descs without replaying."""
    sizes = []
    dec = _Decoder(capture, {})
    for ev in capture.events:
        if ev.call == "create_texture2d" and ev.args:
            try:
                desc = dec(ev.args[0])
            except (KeyError, TypeError, ValueError):
                continue
            if BindFlag.parse(desc.bind_flags) & _OUTPUTS:
                sizes.append((int(desc.width), int(desc.height)))
    return sizes


def pixel_history(capture: Capture, x: int, y: int, *, until: int | None = None) -> PixelHistory:
    """Every event up to ``until`` (default: the last) that touched pixel (x, y): see the
    module docstring.  Replays the capture once."""
    for name, v in (("x", x), ("y", y)):
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < 0:
            raise CaptureError(f"pixel {name} must be a non-negative integer, got {v!r}")
    x, y = int(x), int(y)
    sizes = _output_sizes(capture)
    if not sizes:
        raise CaptureError("the capture creates no render target, depth-stencil or UAV texture; "
                           "pixel history needs one")
    if not any(x < w and y < h for w, h in sizes):
        shown = ", ".join(sorted({f"{w}x{h}" for w, h in sizes}))
        raise CaptureError(f"pixel ({x}, {y}) lies outside every render target of the capture "
                           f"({shown}); x must be below the width and y below the height")
    if until is not None and not 0 <= until < len(capture.events):
        raise CaptureError(f"event {until} does not exist (the capture has {len(capture.events)} "
                           f"events, 0..{len(capture.events) - 1})")
    obs = _Observer(capture, x, y)
    replay(capture, until, observer=obs)
    return PixelHistory(x, y, obs.events)
