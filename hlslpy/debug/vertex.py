"""Vertex and geometry-shader traces of captured draws, and the mesh table of a draw.

A :class:`VertexProbe` rides along one replayed draw (``PipelineState.probe``): the draw hands
it the vertex shader's inputs exactly as the input assembler fetched them (SV_VertexID and
SV_InstanceID included) and its outputs, the geometry shader's inputs and what it emitted, and
stops the draw before rasterization.  From that:

* :func:`trace_vertex` re-runs one VS invocation traced (one lane: the outputs are the draw's
  own, bit for bit);
* :func:`trace_primitive` re-runs one GS invocation traced; each ``Append`` is an ``append``
  step holding the emitted vertex and each ``RestartStrip`` a ``restart`` step;
* :func:`mesh_table` lists every vertex of the draw: VS inputs and outputs, the GS's emitted
  vertices, clip-space and render-target (viewport) positions.

Vertices are named as the draw sees them: ``vertex`` is the position in the draw's vertex (or
index) stream, 0..count-1, per ``instance``; ``index`` the index-buffer value of indexed draws.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..pipeline.clip import Viewport, viewport_transform
from ..runtime.tracer import Recorder
from .capture import Capture, CaptureError, probe_draw
from .trace import ShaderTrace, trace_run


@dataclass
class VertexProbe:
    """Installed as ``PipelineState.probe`` for one draw; keeps the VS/GS stages' data."""

    vs: Any = None
    vs_bindings: Any = None
    vs_in: dict[str, np.ndarray] = field(default_factory=dict)
    vs_out: dict[str, np.ndarray] = field(default_factory=dict)
    stream: np.ndarray | None = None        # the draw's vertex/index stream (count,)
    keys: np.ndarray | None = None          # (shaded,) (instance << 32) | vertex id, sorted
    prims: Any = None
    gs: Any = None
    gs_bindings: Any = None
    gs_in: dict[str, Any] = field(default_factory=dict)
    gs_out: Any = None                      # StreamOutput
    gs_instances: int = 1
    geometry_out: Any = None                # what reaches the rasterizer (draw._Geometry)

    def vertex_stage(self, shader: Any, bindings: Any, vs_in: dict[str, Any], vs_out: dict[str, Any],
                     stream: np.ndarray, keys: np.ndarray, local: np.ndarray, prims: Any) -> None:
        self.vs, self.vs_bindings, self.vs_in, self.vs_out = shader, bindings, vs_in, vs_out
        self.stream, self.keys, self.prims = np.asarray(stream), np.asarray(keys), prims

    def geometry_stage(self, shader: Any, bindings: Any, inputs: dict[str, Any], so: Any, instances: int) -> None:
        self.gs, self.gs_bindings, self.gs_in, self.gs_out, self.gs_instances = shader, bindings, inputs, so, instances

    def geometry(self, geo: Any) -> bool:
        self.geometry_out = geo
        return True                          # stop the draw: the rasterizer is not needed

    # -- lookups
    def row(self, vertex: int, instance: int) -> int:
        """The shaded row of draw vertex ``vertex`` of ``instance`` (clear errors otherwise)."""
        assert self.stream is not None and self.keys is not None and self.prims is not None
        count, inst = int(self.stream.size), int(self.prims.instance_count)
        if not 0 <= vertex < count:
            raise CaptureError(f"vertex {vertex} is out of range: the draw has {count} vertices (0..{count - 1})")
        if not 0 <= instance < inst:
            raise CaptureError(f"instance {instance} is out of range: the draw has {inst} instance(s) (0..{inst - 1})")
        key = (int(instance) << 32) | (int(self.stream[vertex]) & 0xFFFFFFFF)
        r = int(np.searchsorted(self.keys, key))
        if r >= self.keys.size or int(self.keys[r]) != key:
            raise CaptureError(f"vertex {vertex} of instance {instance} is not shaded: it belongs to no complete "
                               "primitive of the draw (a strip-cut index, or the incomplete end of the list)")
        return r


def _probe(capture: Capture, event_id: int, purpose: str) -> VertexProbe:
    probe = VertexProbe()
    probe_draw(capture, event_id, probe, purpose)
    if probe.vs is None:
        raise CaptureError(f"event {event_id} shades no vertices (its vertex or instance count is 0)")
    return probe


def trace_vertex(capture: Capture, event_id: int, vertex_index: int, instance: int = 0) -> ShaderTrace:
    """The traced vertex-shader invocation of draw ``event_id`` for one vertex (see the module
    docstring for the numbering); ``trace.outputs`` equal the draw's VS outputs bit for bit."""
    probe = _probe(capture, event_id, "vertex traces")
    r = probe.row(int(vertex_index), int(instance))
    inputs = {k: np.array(np.asarray(v)[r:r + 1]) for k, v in probe.vs_in.items()}
    b = probe.vs_bindings
    return trace_run(probe.vs, inputs, lanes=1, resources=b.resources, cbuffer_data=b.cbuffer_data)


def _slice(v: Any, lane: int) -> Any:
    if isinstance(v, dict):
        return {k: _slice(x, lane) for k, x in v.items()}
    return np.array(np.asarray(v)[lane:lane + 1])


def trace_primitive(capture: Capture, event_id: int, primitive_id: int, instance: int = 0,
                    gs_instance: int = 0) -> ShaderTrace:
    """The traced geometry-shader invocation of draw ``event_id`` for input primitive
    ``primitive_id`` (SV_PrimitiveID) of draw ``instance`` ([instance(n)] GS: ``gs_instance``).

    Every Append is an ``append`` step whose ``value`` is the emitted vertex, every RestartStrip a
    ``restart`` step; ``trace.outputs`` are the vertices the invocation emitted (after the
    maxvertexcount cut, D3D11.3 §13.5), by output member."""
    probe = _probe(capture, event_id, "primitive traces")
    if probe.gs is None:
        raise CaptureError(f"event {event_id} ({capture.events[event_id].name}) has no geometry shader bound "
                           "(GSSetShader was not called, or set NULL): there is no primitive to trace; "
                           "trace its vertices instead (--vertex N)")
    prims = probe.prims
    hit = np.flatnonzero((prims.primitive_id == primitive_id) & (prims.instance_id == instance))
    if hit.size == 0:
        per = int(np.count_nonzero(prims.instance_id == 0))
        raise CaptureError(f"primitive {primitive_id} of instance {instance} is out of range: the draw assembles "
                           f"{per} primitive(s) per instance (0..{per - 1}) and {prims.instance_count} instance(s)")
    if not 0 <= gs_instance < probe.gs_instances:
        raise CaptureError(f"GS instance {gs_instance} is out of range: the geometry shader runs "
                           f"[instance({probe.gs_instances})]")
    lane = int(hit[0]) * probe.gs_instances + int(gs_instance)
    inputs = _slice(probe.gs_in, lane)
    rec = Recorder()
    b = probe.gs_bindings
    so = probe.gs.run_geometry(inputs, lanes=1, tracer=rec, resources=b.resources, cbuffer_data=b.cbuffer_data)
    outputs = {k.replace("m_", ""): v for k, v in so.vertices.items()}
    tr = ShaderTrace(probe.gs, rec, outputs, lane=0, inputs=inputs)
    tr.emitted = so                      # the assembled strips of this invocation
    tr._resources, tr._cbuffer_data = b.resources, b.cbuffer_data
    return tr


# ------------------------------------------------------------------------------- mesh table

@dataclass
class StageTable:
    """One stage's vertices as columns: ``columns`` name -> (rows, ...) array."""

    stage: str                            # "vs" | "gs"
    columns: dict[str, np.ndarray]
    clip: np.ndarray | None               # (rows, 4) SV_Position, clip space
    screen: np.ndarray | None             # (rows, 4) render-target x, y, z and 1/w (§15.5-15.6)

    @property
    def rows(self) -> int:
        return int(next(iter(self.columns.values())).shape[0]) if self.columns else 0


@dataclass
class MeshTable:
    """Every vertex of one draw, the way a graphics debugger's mesh view lists them."""

    event: int
    topology: str
    vs: StageTable
    gs: StageTable | None

    def to_json(self) -> dict[str, Any]:
        def stage(t: StageTable | None) -> Any:
            if t is None:
                return None
            return {"rows": t.rows, "columns": {k: v.tolist() for k, v in t.columns.items()},
                    "clip": None if t.clip is None else t.clip.tolist(),
                    "screen": None if t.screen is None else t.screen.tolist()}
        return {"event": self.event, "topology": self.topology, "vs": stage(self.vs), "gs": stage(self.gs)}


def _position(outputs: list[Any], values: dict[str, Any], rows: int) -> np.ndarray | None:
    e = next((o for o in outputs if (o.system_value or "").upper() == "SV_POSITION"), None)
    if e is None:
        return None
    for k, v in values.items():
        if k.upper() == e.semantic.upper():
            return np.asarray(v, np.float32).reshape(rows, 4)
    return None


def _screen(clip: np.ndarray | None, viewports: list[Viewport], which: np.ndarray | None) -> np.ndarray | None:
    """Render-target positions through each vertex's viewport (index out of range: none, NaN)."""
    if clip is None or not viewports:
        return None
    vp = np.zeros(clip.shape[0], np.int64) if which is None else which.astype(np.int64)
    out = np.full(clip.shape, np.nan, np.float32)
    for i, v in enumerate(viewports):
        sel = vp == i
        if sel.any():
            out[sel] = viewport_transform(clip[sel], v)
    return out


def mesh_table(capture: Capture, event_id: int) -> MeshTable:
    """VS inputs and outputs of every vertex of draw ``event_id`` (rows in draw order: instance,
    then vertex), and the GS's emitted vertices with their source primitive, each with its
    clip-space and render-target position (viewport of SV_ViewportArrayIndex, else 0)."""
    probe = VertexProbe()
    r = probe_draw(capture, event_id, probe, "mesh tables")
    if probe.vs is None:
        raise CaptureError(f"event {event_id} shades no vertices (its vertex or instance count is 0)")
    viewports = list(r.context.state.viewports)
    assert probe.stream is not None and probe.keys is not None
    count, inst = probe.stream.size, int(probe.prims.instance_count)
    vert = np.tile(np.arange(count, dtype=np.int64), inst)
    instance = np.repeat(np.arange(inst, dtype=np.int64), count)
    keys = (instance << 32) | (probe.stream[vert].astype(np.int64) & 0xFFFFFFFF)
    row = np.minimum(np.searchsorted(probe.keys, keys), probe.keys.size - 1)
    shaded = probe.keys[row] == keys
    vert, instance, row = vert[shaded], instance[shaded], row[shaded]
    indexed = capture.events[event_id].call.startswith("draw_indexed")
    cols: dict[str, np.ndarray] = {"vertex": vert, "instance": instance}
    if indexed:
        cols["index"] = probe.stream[vert].astype(np.int64)
    for k, v in probe.vs_in.items():
        cols[f"in.{k}"] = np.asarray(v)[row]
    for k, v in probe.vs_out.items():
        cols[f"out.{k}"] = np.asarray(v)[row]
    vs_refl = probe.vs.reflection
    clip = _position(vs_refl.outputs, probe.vs_out, len(probe.keys))
    clip = None if clip is None else clip[row]
    vs = StageTable("vs", cols, clip, _screen(clip, viewports, None) if probe.gs is None else None)
    gs = None
    if probe.gs is not None:
        geo = probe.geometry_out
        so = probe.gs_out
        nvert = int(geo.nv)
        lane = np.repeat(np.arange(so.emitted.size), so.emitted)[:nvert]
        gcols: dict[str, np.ndarray] = {
            "vertex": np.arange(nvert, dtype=np.int64),
            "primitive": probe.prims.primitive_id[lane // probe.gs_instances].astype(np.int64),
            "instance": probe.prims.instance_id[lane // probe.gs_instances].astype(np.int64)}
        if probe.gs_instances > 1:
            gcols["gs_instance"] = lane % probe.gs_instances
        for k, v in geo.values.items():
            gcols[f"out.{k}"] = np.asarray(v)
        gclip = np.asarray(geo.clip_pos, np.float32) if nvert else None
        vp_out = next((k for k in geo.values if k.upper() == "SV_VIEWPORTARRAYINDEX"), None)
        which = None if vp_out is None else np.asarray(geo.values[vp_out]).reshape(nvert)
        gs = StageTable("gs", gcols, gclip, _screen(gclip, viewports, which))
    return MeshTable(event_id, probe.prims.topology.name, vs, gs)
