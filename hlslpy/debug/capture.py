"""Frame capture and replay: every Device/DeviceContext call of a frame, as data.

Like RenderDoc, capture and analysis are separate: a :class:`Capture` records the calls a
script makes (resource creation with initial data, state changes, clears, map/unmap with the
bytes written, draws and dispatches), with the shader sources they need; :func:`replay`
re-executes them on a fresh device up to any event, bit-identical to the original run.

File format (``.hlslcap``): a zip archive with
``index.json`` — ``{"format": "hlslpy-capture", "version": 1, "events": [...]}``, one event per
call: ``{"id", "target": "device"|"context", "call": "draw_indexed", "args": [...], "kwargs":
{...}, "result": object id or null, "group": marker path}`` — and ``arrays.npz`` — every
array or byte string an event refers to, by key.  Arguments are encoded as plain JSON with
tags: ``{"$obj": n}`` an object a previous event created, ``{"$arr": key}`` an array,
``{"$bytes": key}`` bytes, ``{"$enum": "hlslpy.pipeline.states.CullMode", "name": "NONE"}``,
``{"$desc": "hlslpy.pipeline.states.RasterizerDesc", "fields": {...}}``, ``{"$shader": {...}}``
the sources and options of a compiled shader, ``{"$tuple": [...]}``.
"""

from __future__ import annotations

import dataclasses
import enum
import importlib
import io
import json
import re
import zipfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

FORMAT = "hlslpy-capture"
VERSION = 1


class CaptureError(ValueError):
    """A capture that cannot be written or read (names the event and the argument)."""


@dataclasses.dataclass
class Event:
    id: int
    target: str                      # "device" | "context"
    call: str
    args: list[Any]
    kwargs: dict[str, Any]
    result: int | None = None        # object id of what the call returned (create_*)
    group: tuple[str, ...] = ()      # marker path (begin_event/end_event)

    @property
    def name(self) -> str:
        """The D3D11 name of the call (``DrawIndexed``)."""
        if self.call == "_restore_contents":                    # Map/Unmap: the bytes written
            return "ID3D11DeviceContext::Unmap"
        words = self.call.split("_")
        if words[0] in _STAGE_PREFIXES:                         # ia_set_... -> IASet...
            words[0] = words[0].upper()
        name = "".join(w if w.isupper() else w.capitalize() for w in words)
        name = re.sub(r"(\d)d\b", r"\1D", name)                 # Texture2d -> Texture2D
        return ("ID3D11Device::" if self.target == "device" else "ID3D11DeviceContext::") + name


#: the pipeline-stage prefixes of D3D11 method names (IASetInputLayout, OMSetRenderTargets, ...)
_STAGE_PREFIXES = frozenset({"ia", "vs", "hs", "ds", "gs", "so", "rs", "ps", "om", "cs"})


class _Encoder:
    def __init__(self, cap: Capture):
        self.cap = cap

    def __call__(self, v: Any, where: str) -> Any:
        cap = self.cap
        if v is None or isinstance(v, bool | int | float | str):
            return v
        if isinstance(v, np.generic):
            return v.item()
        oid = cap._ids.get(id(v))
        if oid is not None:
            return {"$obj": oid}
        from ..shader import Shader
        if isinstance(v, Shader):
            if v.origin is None:
                raise CaptureError(f"{where}: this shader was not made by hlslpy.compile, so its sources "
                                   "are unknown; compile it with hlslpy.compile to capture it")
            return {"$shader": v.origin}
        res = _standalone_resource(v)
        if res is not None:
            # a texture made outside the device (Texture.from_image): its desc and contents
            oid = cap._register(v)
            subs = [cap._store(np.array(np.asarray(v.subresource_bytes(i)[0]).view(np.uint8).reshape(-1)))
                    for i in range(res)]
            return {"$res": {"id": oid, "class": f"{type(v).__module__}.{type(v).__qualname__}",
                             "desc": self(v.desc, f"{where}.desc"), "subresources": subs}}
        if isinstance(v, enum.Enum):
            return {"$enum": f"{type(v).__module__}.{type(v).__qualname__}", "name": v.name}
        if dataclasses.is_dataclass(v) and not isinstance(v, type):
            return {"$desc": f"{type(v).__module__}.{type(v).__qualname__}",
                    "fields": {f.name: self(getattr(v, f.name), f"{where}.{f.name}")
                               for f in dataclasses.fields(v) if f.init}}
        if isinstance(v, bytes | bytearray | memoryview):
            return {"$bytes": cap._store(np.frombuffer(bytes(v), np.uint8))}
        if isinstance(v, np.ndarray):
            return {"$arr": cap._store(v)}
        if isinstance(v, tuple):
            return {"$tuple": [self(x, f"{where}[{i}]") for i, x in enumerate(v)]}
        if isinstance(v, list):
            return [self(x, f"{where}[{i}]") for i, x in enumerate(v)]
        if isinstance(v, dict):
            return {"$dict": [[self(k, where), self(x, f"{where}[{k!r}]")] for k, x in v.items()]}
        if isinstance(v, str | Path):
            return str(v)
        raise CaptureError(f"{where}: cannot capture a {type(v).__name__} argument")


class Capture:
    """Records the calls made on a device and its context (see the module docstring).

    ``with Capture() as cap:`` makes every ``hlslpy.create_device()`` inside the block record
    into ``cap``; ``Capture.record(device, context)`` wraps a pair you already have.
    """

    def __init__(self) -> None:
        self.events: list[Event] = []
        self.arrays: dict[str, np.ndarray] = {}
        self._ids: dict[int, int] = {}
        self._objects: list[Any] = []     # keep them alive so ids stay unique
        self._group: list[str] = []
        self._enc = _Encoder(self)
        self._patched: list[tuple[Any, str, Any]] = []

    # ---------------------------------------------------------------- recording
    def _store(self, a: np.ndarray) -> str:
        key = f"a{len(self.arrays)}"
        self.arrays[key] = np.array(a)
        return key

    def _register(self, obj: Any) -> int:
        oid = self._ids.get(id(obj))
        if oid is None:
            oid = len(self._objects)
            self._objects.append(obj)
            self._ids[id(obj)] = oid
        return oid

    def _record(self, target: str, call: str, args: tuple, kwargs: dict, result: Any) -> Event:
        where = f"event {len(self.events)} ({call})"
        ev = Event(len(self.events), target, call,
                   [self._enc(a, f"{where} argument {i}") for i, a in enumerate(args)],
                   {k: self._enc(v, f"{where} argument {k}") for k, v in kwargs.items()},
                   None, tuple(self._group))
        if result is not None and not isinstance(result, bool | int | float | str | np.ndarray):
            ev.result = self._register(result)
        self.events.append(ev)
        return ev

    def record(self, device: Any, context: Any) -> tuple[Any, Any]:
        """Start recording the calls made on ``device`` and ``context``."""
        self._register(device)
        self._register(context)
        _wrap(self, device, "device")
        _wrap(self, context, "context")
        return device, context

    def begin_event(self, name: str) -> None:
        """Open a marker group (like ID3DUserDefinedAnnotation::BeginEvent)."""
        self._group.append(str(name))

    def end_event(self) -> None:
        if self._group:
            self._group.pop()

    def __enter__(self) -> Capture:
        import hlslpy

        from ..pipeline import context as ctx_mod

        real = ctx_mod.create_device

        def create_device(*a: Any, **k: Any) -> Any:
            dev, ctx = real(*a, **k)
            self.record(dev, ctx)
            return dev, ctx

        # read both originals before patching either: hlslpy.create_device is a lazy alias of
        # the context module's function and would otherwise resolve to the patched one
        originals = [(mod, mod.__dict__.get("create_device")) for mod in (ctx_mod, hlslpy)]
        for mod, old in originals:
            self._patched.append((mod, "create_device", old))
            mod.create_device = create_device
        return self

    def __exit__(self, *exc: Any) -> None:
        for mod, name, old in reversed(self._patched):
            if old is None:
                mod.__dict__.pop(name, None)
            else:
                setattr(mod, name, old)
        self._patched.clear()

    # ---------------------------------------------------------------- files
    def save(self, path: str | Path) -> None:
        index = {"format": FORMAT, "version": VERSION,
                 "events": [{"id": e.id, "target": e.target, "call": e.call, "args": e.args,
                             "kwargs": e.kwargs, "result": e.result, "group": list(e.group)}
                            for e in self.events]}
        buf = io.BytesIO()
        np.savez_compressed(buf, **self.arrays)
        with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("index.json", json.dumps(index, indent=1))
            z.writestr("arrays.npz", buf.getvalue())

    @classmethod
    def load(cls, path: str | Path) -> Capture:
        try:
            with zipfile.ZipFile(path) as z:
                index = json.loads(z.read("index.json"))
                npz = np.load(io.BytesIO(z.read("arrays.npz")), allow_pickle=False)
                arrays = {k: npz[k] for k in npz.files}
        except (OSError, KeyError, zipfile.BadZipFile, json.JSONDecodeError, ValueError) as e:
            raise CaptureError(f"{path}: not an hlslpy capture ({e})") from None
        if index.get("format") != FORMAT:
            raise CaptureError(f"{path}: not an hlslpy capture (format {index.get('format')!r})")
        if index.get("version") != VERSION:
            raise CaptureError(f"{path}: capture version {index.get('version')} is not supported (expected {VERSION})")
        cap = cls()
        cap.arrays = arrays
        cap.events = [Event(e["id"], e["target"], e["call"], e["args"], e["kwargs"], e.get("result"),
                            tuple(e.get("group", ()))) for e in index["events"]]
        return cap

    def tree(self) -> list[dict[str, Any]]:
        """Events grouped by their markers: [{"name", "events": [...], "children": [...]}]."""
        root: dict[str, Any] = {"name": "", "events": [], "children": []}
        for e in self.events:
            node = root
            for g in e.group:
                nxt = next((ch for ch in node["children"] if ch["name"] == g), None)
                if nxt is None:
                    nxt = {"name": g, "events": [], "children": []}
                    node["children"].append(nxt)
                node = nxt
            node["events"].append(e.id)
        return root["children"] + ([{"name": "", "events": root["events"], "children": []}] if root["events"] else [])


_SKIP = {"messages", "reflection"}


def _wrap(cap: Capture, obj: Any, target: str) -> None:
    """Replace the public methods of ``obj`` (on the instance) with recording ones."""
    for name in dir(type(obj)):
        if name.startswith("_") or name in _SKIP:
            continue
        attr = getattr(type(obj), name, None)
        if not callable(attr) or isinstance(attr, property):
            continue
        bound = getattr(obj, name)
        setattr(obj, name, _recorder(cap, target, name, bound))


def _recorder(cap: Capture, target: str, name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
    depth = [0]

    def call(*args: Any, **kwargs: Any) -> Any:
        if depth[0]:
            return fn(*args, **kwargs)
        depth[0] += 1
        try:
            result = fn(*args, **kwargs)
        finally:
            depth[0] -= 1
        if name == "unmap":
            # what the script wrote through the mapping is the resource's new content
            res = args[0] if args else kwargs.get("resource")
            sub = args[1] if len(args) > 1 else kwargs.get("subresource", 0)
            raw = _resource_bytes(res, sub)
            cap._record(target, "_restore_contents", (res, sub, raw), {}, None)
            return result
        if name == "map":
            return result
        if name.startswith("create_") and name.endswith(("_shader", "_shader_with_stream_output")) \
                and hasattr(result, "shader"):
            # store the compiled shader's sources, not a path: captures are self-contained
            args = (result.shader, *args[1:])
        cap._record(target, name, args, kwargs, result)
        return result

    call.__name__ = name
    call.__doc__ = getattr(fn, "__doc__", None)
    return call


def _standalone_resource(v: Any) -> int | None:
    """Subresource count of a texture/buffer object not made by a recorded device call."""
    from ..pipeline.resources import Resource
    if not isinstance(v, Resource):
        return None
    count = getattr(v, "subresource_count", None)
    n = count() if callable(count) else count
    if n is None:
        n = getattr(v, "mip_levels", 1) * getattr(v, "array_size", 1)
    return int(n)


def _resource_bytes(res: Any, sub: int) -> np.ndarray:
    """A copy of one subresource's bytes (what a Map/Unmap pair left in it)."""
    f = getattr(res, "subresource_bytes", None)
    if not callable(f):
        raise CaptureError(f"cannot read the contents of {type(res).__name__} after unmap")
    data = f(sub)[0]
    return np.array(np.asarray(data).view(np.uint8).reshape(-1))


# ------------------------------------------------------------------ replay

class _Decoder:
    def __init__(self, cap: Capture, objects: dict[int, Any]):
        self.cap = cap
        self.objects = objects

    def __call__(self, v: Any) -> Any:
        if isinstance(v, list):
            return [self(x) for x in v]
        if not isinstance(v, dict):
            return v
        if "$obj" in v:
            return self.objects[v["$obj"]]
        if "$arr" in v:
            return np.array(self.cap.arrays[v["$arr"]])
        if "$bytes" in v:
            return self.cap.arrays[v["$bytes"]].tobytes()
        if "$tuple" in v:
            return tuple(self(x) for x in v["$tuple"])
        if "$dict" in v:
            return {self(k): self(x) for k, x in v["$dict"]}
        if "$enum" in v:
            return getattr(_lookup(v["$enum"]), v["name"])
        if "$desc" in v:
            cls = _lookup(v["$desc"])
            return cls(**{k: self(x) for k, x in v["fields"].items()})
        if "$shader" in v:
            return _recompile(v["$shader"])
        if "$res" in v:
            spec = v["$res"]
            cls = _lookup(spec["class"])
            from ..pipeline.resources import SubresourceData
            data = [SubresourceData(self.cap.arrays[k].tobytes()) for k in spec["subresources"]]
            obj = cls(self(spec["desc"]), data)
            self.objects[spec["id"]] = obj
            return obj
        return {k: self(x) for k, x in v.items()}


def _lookup(path: str) -> Any:
    mod, _, qual = path.rpartition(".")
    if not mod.startswith("hlslpy."):
        raise CaptureError(f"capture refers to {path!r}, which is not part of hlslpy")
    obj: Any = importlib.import_module(mod)
    for part in qual.split("."):
        obj = getattr(obj, part)
    return obj


def _recompile(origin: dict[str, Any]) -> Any:
    import hlslpy
    files = origin["files"]

    def read(path: str) -> str:
        if path in files:
            return files[path]
        raise OSError(path)

    return hlslpy.compile(files[origin["name"]], entry=origin["entry"], profile=origin["profile"],
                          defines=origin.get("defines") or None, include_dirs=origin.get("include_dirs") or (),
                          filename=origin["name"], read_file=read)


@dataclasses.dataclass
class Replay:
    """The state after replaying a capture: the device, context and every recreated object."""

    device: Any
    context: Any
    objects: dict[int, Any]
    until: int


def replay(capture: Capture, until: int | None = None, *, observer: Any = None) -> Replay:
    """Re-execute the capture on a fresh device up to and including event ``until``.

    ``observer`` (the pixel history's) is told ``start(device, context, objects)`` once, then
    ``before(event)`` and ``after(event)`` around every event."""
    from ..pipeline.context import create_device

    dev, ctx = create_device()
    objects: dict[int, Any] = {0: dev, 1: ctx}
    dec = _Decoder(capture, objects)
    last = len(capture.events) - 1 if until is None else int(until)
    if not -1 <= last < len(capture.events):
        raise CaptureError(f"event {until} does not exist (the capture has {len(capture.events)} events)")
    if observer is not None:
        observer.start(dev, ctx, objects)
    for ev in capture.events[: last + 1]:
        if observer is not None:
            observer.before(ev)
        _execute(ev, dev, ctx, dec, objects)
        if observer is not None:
            observer.after(ev)
    return Replay(dev, ctx, objects, last)


def _execute(ev: Event, dev: Any, ctx: Any, dec: _Decoder, objects: dict[int, Any]) -> None:
    target = dev if ev.target == "device" else ctx
    args = [dec(a) for a in ev.args]
    kwargs = {k: dec(v) for k, v in ev.kwargs.items()}
    if ev.call == "_restore_contents":
        res, sub, raw = args
        _write_back(res, sub, raw)
        return
    result = getattr(target, ev.call)(*args, **kwargs)
    if ev.result is not None:
        objects[ev.result] = result


def probe_draw(capture: Capture, event_id: int, probe: Any, purpose: str, *,
               scissor: tuple[int, int, int, int] | None = None, history: Any = None) -> Replay:
    """Run draw ``event_id`` with ``probe`` installed as ``PipelineState.probe`` (the debugger's
    hook into one draw) on the state just before it; ``purpose`` words the error when the event
    is not a draw ("pixel traces").

    The replayed state before the draw is kept (one capture at a time) and the draw's outputs —
    render targets, depth/stencil, UAVs and their hidden counters — are put back afterwards, so
    a second question about the same draw costs one draw, not a replay of the frame.
    ``scissor`` (left, top, right, bottom) restricts rasterization for this run only (ANDed
    with the draw's own scissor rectangles, §15.7): a pixel probe needs the quads at its pixel
    only, and a quad's inputs, coverage and derivatives do not depend on the other pixels.
    ``history`` (a pixel-history recorder) is installed as ``PipelineState.history`` too."""
    if not 0 <= event_id < len(capture.events):
        raise CaptureError(f"event {event_id} does not exist (the capture has {len(capture.events)} events)")
    ev = capture.events[event_id]
    if not ev.call.startswith("draw"):
        raise CaptureError(f"event {event_id} is {ev.name}, not a draw; {purpose} need a Draw* event")
    r, saved = _replay_before(capture, event_id)
    state = r.context.state
    _prime_depth(r.context, _BEFORE["depth"])
    kept = (state.rasterizer, list(state.scissor_rects))
    if scissor is not None:
        _restrict(state, scissor)
    state.probe = probe
    state.history = history
    try:
        dec = _Decoder(capture, r.objects)
        getattr(r.context, ev.call)(*[dec(a) for a in ev.args], **{k: dec(v) for k, v in ev.kwargs.items()})
    finally:
        state.probe = None
        state.history = None
        state.rasterizer, state.scissor_rects = kept[0], kept[1]
        _restore_outputs(saved)
        r.context._depth_cache.clear()
    return r


_BEFORE: dict[str, Any] = {}     # the last state kept: capture, events, event, replay, outputs


def _replay_before(capture: Capture, event_id: int) -> tuple[Replay, list[Any]]:
    """The replayed state just before ``event_id`` and copies of what its draw may write."""
    b = _BEFORE
    if b.get("capture") is capture and b.get("events") == len(capture.events) and b.get("event") == event_id:
        return b["replay"], b["outputs"]
    r = replay(capture, until=event_id - 1)
    _BEFORE.clear()
    _BEFORE.update(capture=capture, events=len(capture.events), event=event_id, replay=r,
                   outputs=_save_outputs(r.context.state), depth=_decoded_depth(r.context.state))
    return r, _BEFORE["outputs"]


def _decoded_depth(state: Any) -> list[tuple[Any, Any, Any]]:
    """The bound depth/stencil view's slices as the output merger decodes them, kept so each
    probe run starts from a copy instead of decoding the bytes again."""
    from ..pipeline.draw import _ds_key, depth_target

    dsv = state.depth_stencil_view
    if dsv is None:
        return []
    tex = dsv.resource
    out = []
    for s in range(dsv.array_size):
        idx = tex.subresource_index(dsv.mip_slice, dsv.first_array_slice + s)
        out.append(((id(tex), idx), _ds_key(dsv), depth_target(dsv, None, s)))
    return out


def _prime_depth(context: Any, decoded: list[tuple[Any, Any, Any]]) -> None:
    from ..pipeline.output_merger import DepthStencilTarget

    for key, version, t in decoded:
        copy = DepthStencilTarget(t.depth.copy(), None if t.stencil is None else t.stencil.copy(), t.format)
        context._depth_cache[key] = (version, copy)


def _save_outputs(state: Any) -> list[tuple[Any, list[np.ndarray], list[tuple[Any, int]], int]]:
    """Copies of what a draw may write: the bound RTVs', DSV's and UAVs' resources."""
    views = [v for v in list(state.render_targets) + [state.depth_stencil_view] + list(state.om_uavs)
             if v is not None]
    out = []
    seen: set[int] = set()
    for v in views:
        res = v.resource
        if id(res) in seen:
            continue
        seen.add(id(res))
        arrays = list(res.subresources) if hasattr(res, "storage") else [res.data]
        counters = [(u, u.counter) for u in state.om_uavs if u is not None and u.resource is res]
        out.append((res, [a.copy() for a in arrays], counters, res.version))
    return out


def _restore_outputs(saved: list[tuple[Any, list[np.ndarray], list[tuple[Any, int]], int]]) -> None:
    for res, arrays, counters, version in saved:
        if hasattr(res, "storage"):
            # a texture: its own arrays, without first applying the draw's deferred depth write
            live = [res.storage(i) for i in range(len(arrays))]
            res.subresources = live                  # drops the deferred writes, same arrays
        else:
            live = [res.data]
        for dst, src in zip(live, arrays, strict=True):
            dst[...] = src
        for u, c in counters:
            u.counter = c
        res.version = version      # the bytes are those of that version again (caches stay valid)


def _restrict(state: Any, rect: tuple[int, int, int, int]) -> None:
    from ..pipeline.states import RasterizerDesc

    rs = state.rasterizer or RasterizerDesc()
    x0, y0, x1, y1 = rect
    if rs.scissor_enable:       # a viewport without a rectangle stays empty, as in the draw
        rects = [(max(a, x0), max(b, y0), max(max(a, x0), min(c, x1)), max(max(b, y0), min(d, y1)))
                 for a, b, c, d in state.scissor_rects]
    else:
        rects = [rect] * 16
    state.rasterizer = dataclasses.replace(rs, scissor_enable=True)
    state.scissor_rects = rects


def _write_back(res: Any, sub: int, raw: np.ndarray) -> None:
    """Put the bytes a Map/Unmap pair wrote back into the replayed resource."""
    data = np.asarray(res.subresource_bytes(sub)[0]).view(np.uint8).reshape(-1)
    if data.size != raw.size:
        raise CaptureError(f"the replayed {type(res).__name__} has {data.size} bytes, the capture {raw.size}")
    data[:] = raw
    bump = getattr(res, "_bump", None) or getattr(res, "touch", None)
    if callable(bump):
        bump()


@contextmanager
def capturing() -> Iterator[Capture]:
    """``with capturing() as cap: run_the_script()`` — the same as ``with Capture() as cap``."""
    cap = Capture()
    with cap:
        yield cap


def capture(fn: Callable[[], Any]) -> Capture:
    """Run ``fn`` (a frame: it creates its device with hlslpy.create_device) and capture it."""
    with Capture() as cap:
        fn()
    return cap
