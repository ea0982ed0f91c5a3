"""One Draw* (or Dispatch) call through the reference pipeline, exactly as D3D11 defines it.

    input assembler (ia)  ->  vertex shader over the draw's unique vertices  ->  geometry
    shader over all input primitives  ->  clip  ->  viewport  ->  cull + rasterize (quads)  ->
    attribute interpolation  ->  pixel shader over all quads (UAVs)  ->  output merger
    (depth/stencil, blend)  ->  render target / depth slices

Stage by stage (D3D11.3 functional spec section numbers):

* IA (8): vertices fetched by the input layout, indices read from the index buffer, strips cut
  at the cut value, SV_VertexID / SV_InstanceID generated (``ia``).
* VS (9): run once per *unique* (index value, instance) the primitives reference, as a
  post-transform vertex cache would; a vertex shared by many triangles is shaded once.  Its
  outputs are matched to the next stage's inputs by semantic name and index (the linkage
  rules, 4.4.3 "Signatures": same name/index, the reader's components written, same type).
* GS (13): one ``Shader.run_geometry`` over every input primitive (adjacency included, 8.15),
  times its ``[instance(N)]`` count (13.2.1: instance i of a primitive follows instance i - 1,
  with an implicit cut), with SV_PrimitiveID and SV_GSInstanceID.  What it emits is assembled
  in input-primitive order, then emission order (13.3, 4.2 fixed order); incomplete strips are
  dropped (13.7).  Per-primitive system values come from the leading vertex (13.4):
  SV_RenderTargetArrayIndex picks the render-target / depth slice (15.15, out of range: slice
  0) and SV_ViewportArrayIndex the viewport and scissor rectangle (15.8.1, out of range: 0).
* Rasterizer (15): clipping to the view volume with a guard band (15.4, ``clip``), viewport
  transform (15.6), culling, depth bias and the scissor (15.10, 15.11, 15.7) and the top-left
  rule in 2x2 quads (``raster``); in wireframe fill mode (15.13) each triangle's original edges
  as aliased lines, with the triangle's IsFrontFace and depth bias.  Large draws arrive in
  chunks of bounded size, in rasterization order, so memory stays bounded; each chunk is
  shaded and merged before the next.  Primitives of different viewports are rasterized per viewport and put back in
  rasterization order.
* Interpolation (16.4): every pixel-shader input of every lane of every quad, helper lanes
  included: ``linear`` (the default) with perspective correction, ``noperspective`` in screen
  space, ``nointerpolation`` (and every integer input) from the leading vertex (8.14) with its
  bits untouched.  Centroid and sample modifiers evaluate at the pixel centre (one sample per
  pixel).  SV_Position is (x + 0.5, y + 0.5, z, 1/(interpolated 1/w)) (16.3), SV_IsFrontFace
  (15.12), SV_PrimitiveID (8.17), SV_SampleIndex 0, SV_Coverage the pixel's coverage bit.
* PS (16): all quads of a chunk in one ``Shader.run(..., quads=True)``; discarded lanes and
  helper lanes produce no output (16.13).  ``[earlydepthstencil]`` runs depth/stencil first
  (16.12.1).  UAVs (16.10) are the bound views' memory; invocations run in rasterization order,
  so writes and atomics resolve as if one at a time in that order, and helper lanes (and lanes
  that failed the early test) do not touch them (16.12.2).
* OM (17): ``output_merger.merge`` in rasterization order, straight on the bound views' bytes,
  per render-target array slice.
* CS (18): ``dispatch`` runs ``Shader.dispatch`` with the compute stage's bindings.

Constant buffers, shader resources, samplers and UAVs are bound by register through the
shader's reflection (slot -> cbuffer name / variable name), as the runtime binds ``b#``, ``t#``,
``s#``, ``u#``.  No Python loop runs per vertex, primitive or pixel.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from ..lang import types as T
from ..lang.usage import is_read, read_paths
from ..runtime import sampling
from ..runtime.resources import Sampler, TextureView
from ..runtime.uav import RWStructuredBufferView, RWTextureView
from .clip import (
    ClippedLines,
    ClippedTriangles,
    Viewport,
    clip_lines,
    clip_points,
    clip_triangles,
    to_source_barycentrics,
    viewport_transform,
)
from .errors import PipelineError
from .formats import Format, format_info
from .ia import (
    InputLayout,
    Primitives,
    PrimitiveTopology,
    assemble,
    fetch_vertices,
    read_indices,
    strip_cut_value,
)
from .output_merger import (
    ColorTarget,
    DepthStencilTarget,
    OutputMergerState,
    PixelFragments,
    clamp_depth,
    early_depth_stencil,
    merge,
    one_per_pixel,
    prepare_depth,
)
from .raster import (
    Fragments,
    depth_bias,
    line_mode,
    max_depth_slope,
    rasterize_lines,
    rasterize_points,
    rasterize_triangles_chunks,
    rasterize_wireframe,
)
from .resources import (
    REQ_TEXTURE2D_U_OR_V_DIMENSION,
    Buffer,
    DepthStencilView,
    RenderTargetView,
    SrvDimension,
    UnorderedAccessView,
    ViewBindingError,
)
from .states import (
    BlendDesc,
    ComparisonFunc,
    CullMode,
    DepthStencilDesc,
    DepthWriteMask,
    FillMode,
    RasterizerDesc,
)
from .stream_output import SO_BUFFER_SLOT_COUNT

__all__ = ["DrawCall", "PipelineState", "StageBindings", "draw", "MAX_QUADS_PER_CHUNK"]

MAX_QUADS_PER_CHUNK = 1 << 16
"""Quads shaded and merged at once (262144 lanes): bounds the pixel shader's temporaries."""

CONSTANT_BUFFER_SLOTS = 14      # D3D11_COMMONSHADER_CONSTANT_BUFFER_API_SLOT_COUNT
SHADER_RESOURCE_SLOTS = 128     # D3D11_COMMONSHADER_INPUT_RESOURCE_SLOT_COUNT
SAMPLER_SLOTS = 16              # D3D11_COMMONSHADER_SAMPLER_SLOT_COUNT
RENDER_TARGET_SLOTS = 8         # D3D11_SIMULTANEOUS_RENDER_TARGET_COUNT
VERTEX_BUFFER_SLOTS = 32        # D3D11_IA_VERTEX_INPUT_RESOURCE_SLOT_COUNT
UAV_SLOTS = 8                   # D3D11_PS_CS_UAV_REGISTER_COUNT (shared with the RTVs in the OM)
VIEWPORT_SLOTS = 16             # D3D11_VIEWPORT_AND_SCISSORRECT_OBJECT_COUNT_PER_PIPELINE
GS_MAX_INSTANCE_COUNT = 32      # D3D11_GS_MAX_INSTANCE_COUNT

_F32 = np.float32
_STAGE_NAMES = {"vs": "Vertex Shader", "ps": "Pixel Shader", "gs": "Geometry Shader",
                "cs": "Compute Shader"}
_IA_GENERATED = ("SV_VERTEXID", "SV_INSTANCEID")
Warn = Callable[[str], None]


# --------------------------------------------------------------------------------------------
# state handed over by the device context


@dataclass
class StageBindings:
    """What one shader stage has bound: constant buffers (b#), views (t#), samplers (s#)."""

    constant_buffers: list[Any] = field(default_factory=lambda: [None] * CONSTANT_BUFFER_SLOTS)
    shader_resources: list[Any] = field(default_factory=lambda: [None] * SHADER_RESOURCE_SLOTS)
    samplers: list[Any] = field(default_factory=lambda: [None] * SAMPLER_SLOTS)
    #: compute only (CSSetUnorderedAccessViews); the pixel shader's UAVs belong to the OM
    unordered_access_views: list[Any] = field(default_factory=lambda: [None] * UAV_SLOTS)


@dataclass
class PipelineState:
    """The device context's pipeline state, D3D11's defaults (ClearState) when new."""

    topology: PrimitiveTopology = PrimitiveTopology.UNDEFINED
    input_layout: InputLayout | None = None
    vertex_buffers: list[Any] = field(default_factory=lambda: [None] * VERTEX_BUFFER_SLOTS)
    index_buffer: tuple[Buffer, Format, int] | None = None
    vs: Any = None
    ps: Any = None
    gs: Any = None
    cs: Any = None
    stages: dict[str, StageBindings] = field(
        default_factory=lambda: {s: StageBindings() for s in ("vs", "ps", "gs", "cs")})
    rasterizer: RasterizerDesc | None = None
    viewports: list[Viewport] = field(default_factory=list)
    scissor_rects: list[tuple[int, int, int, int]] = field(default_factory=list)
    blend: BlendDesc | None = None
    blend_factor: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    sample_mask: int = 0xFFFFFFFF
    depth_stencil: DepthStencilDesc | None = None
    stencil_ref: int = 0
    render_targets: list[RenderTargetView | None] = field(
        default_factory=lambda: [None] * RENDER_TARGET_SLOTS)
    depth_stencil_view: DepthStencilView | None = None
    #: OMSetRenderTargetsAndUnorderedAccessViews: UAV slots u0..u7, numbered with the RTVs
    om_uavs: list[UnorderedAccessView | None] = field(default_factory=lambda: [None] * UAV_SLOTS)
    #: SOSetTargets: the stream-output buffers of slots 0..3
    so_targets: list[Buffer | None] = field(default_factory=lambda: [None] * SO_BUFFER_SLOT_COUNT)
    #: the debugger's pixel probe (hlslpy.debug.pixel): records the pixel-shader inputs of every
    #: quad that covers one pixel (and with ``shade`` runs the PS for the draw), or its vertex probe (hlslpy.debug.vertex: ``vertex_stage``,
    #: ``geometry_stage``, ``geometry``): the VS/GS inputs and outputs; None in normal draws
    probe: Any = None
    #: the debugger's pixel history (hlslpy.debug.history): sees the fragments of one pixel
    #: through the output merger; None in normal draws
    history: Any = None


@dataclass(frozen=True)
class DrawCall:
    """The arguments of one Draw* call (``api`` is its method name, for messages)."""

    api: str
    count: int
    indexed: bool = False
    start: int = 0                 # StartVertexLocation or StartIndexLocation
    base_vertex: int = 0           # BaseVertexLocation (indexed draws)
    instance_count: int = 1
    start_instance: int = 0


@dataclass
class DrawStats:
    """What a draw did, for tests and the debugger: counts per stage."""

    vertices_shaded: int = 0
    primitives: int = 0
    gs_invocations: int = 0
    gs_primitives: int = 0
    clipped_primitives: int = 0
    quads: int = 0
    quads_shaded: int = 0
    pixels_covered: int = 0
    pixels_shaded: int = 0
    pixels_written: int = 0
    chunks: int = 0
    #: stream output (the D3D11_QUERY_SO_STATISTICS pair): NumPrimitivesWritten and
    #: PrimitivesStorageNeeded
    so_primitives_written: int = 0
    so_primitives_needed: int = 0


# --------------------------------------------------------------------------------------------
# signatures and bindings


def _elem_shape(e: Any) -> tuple[int, ...]:
    try:
        return T.shape_of(e.type)
    except (ValueError, AttributeError):
        return (len(getattr(e, "mask", "xyzw") or "xyzw"),)


def _components(e: Any) -> int:
    shape = _elem_shape(e)
    return int(np.prod(shape)) if shape else 1


def _key(e: Any) -> tuple[str, int]:
    return (str(e.name).upper(), int(e.index))


def _sv(e: Any) -> str | None:
    sv = getattr(e, "system_value", None)
    return sv.upper() if isinstance(sv, str) else None


def _linkage_error(api: str, text: str, msg_id: int, name: str) -> PipelineError:
    return PipelineError(f"ID3D11DeviceContext::{api}: {text} [ EXECUTION ERROR #{msg_id}: {name} ]")


def _link(api: str, stages: str, outputs: dict[tuple[str, int], Any], e: Any) -> Any:
    """The output element that feeds input ``e`` (4.4.3 linkage rules), or the debug layer's
    error: the semantic must be written, with the same component type and enough components."""
    src = outputs.get(_key(e))
    head = f"{stages} linkage error: Signatures between stages are incompatible."
    if src is None:
        raise _linkage_error(
            api, f"{head} The input stage requires Semantic/Index ({e.name},{e.index}) as input, "
            "but it is not provided by the output stage.", 342,
            "DEVICE_SHADER_LINKAGE_SEMANTICNAME_NOT_FOUND")
    if src.component_type != e.component_type:
        raise _linkage_error(
            api, f"{head} Semantic '{e.name}' of the input stage has a hardware register "
            f"component type ({e.component_type}) that is not compatible with the output stage "
            f"({src.component_type}).", 344, "DEVICE_SHADER_LINKAGE_COMPONENTTYPE")
    k = _components(e)
    if k > _components(src):
        raise _linkage_error(
            api, f"{head} Semantic '{e.name}{e.index}' reads {k} components but the output "
            f"stage writes {_components(src)}.", 345, "DEVICE_SHADER_LINKAGE_REGISTERMASK")
    return src


def _output_value(outs: dict[str, Any], e: Any) -> Any:
    if e.semantic in outs:
        return outs[e.semantic]
    want = e.semantic.upper()
    for k, v in outs.items():
        if k.upper() == want or (k.upper() == e.name.upper() and e.index == 0):
            return v
    raise PipelineError(f"the shader produced no value for output {e.semantic}")


class _Bindings:
    """The constant-buffer bytes and resource objects a stage's shader reads, by name.

    ``uavs`` are the UAV slots the stage sees (the OM's for the pixel shader, CS's own for
    compute; None for stages that cannot have UAVs in D3D11.0).  ``finish()`` runs after the
    shader: it writes back UAV contents that could not be aliased and keeps hidden counters."""

    def __init__(self, stage: str, shader: Any, bound: StageBindings, api: str, strict: bool,
                 warn: Warn, uavs: Sequence[UnorderedAccessView | None] | None = None):
        self.cbuffer_data: dict[str, bytes] = {}
        self.resources: dict[str, Any] = {}
        self._finish: list[Callable[[], None]] = []
        refl = shader.reflection
        unit = _STAGE_NAMES[stage]
        prefix = f"ID3D11DeviceContext::{api}"
        for cb in refl.cbuffers:
            if cb.slot is None:
                continue
            buf = bound.constant_buffers[cb.slot] if cb.slot < CONSTANT_BUFFER_SLOTS else None
            if buf is None:
                if not cb.used:
                    continue
                text = (f"{prefix}: The {unit} unit expects a Constant Buffer to be bound to slot "
                        f"{cb.slot} (cbuffer {cb.name}, {cb.size} bytes), but none is bound. This is "
                        "OK, as reads of an unbound Constant Buffer are defined to return 0. It is "
                        "also possible the developer knows the data will not be used anyway. This "
                        "is only a problem if the developer actually intended to bind a Constant "
                        "Buffer here. [ EXECUTION WARNING #350: DEVICE_DRAW_CONSTANT_BUFFER_NOT_SET ]")
                if strict:
                    raise PipelineError(text + f"  (hlslpy stops here because the shader reads "
                                        f"cbuffer {cb.name}; call {stage.upper()}SetConstantBuffers"
                                        f"({cb.slot}, ...), or create_device(strict=False) to read "
                                        "zeros as D3D11 does.)")
                warn(text)
                self.cbuffer_data[cb.name] = bytes(cb.size)
                continue
            if buf.byte_width < cb.size and cb.used:
                warn(f"{prefix}: The size of the Constant Buffer at slot {cb.slot} of the {unit} "
                     f"unit is too small ({buf.byte_width} bytes provided, {cb.size} bytes, at "
                     f"least, expected). This is OK, as out-of-bounds reads are defined to return "
                     "0. It is also possible the developer knows the missing data will not be "
                     "used anyway. This is only a problem if the developer actually intended to "
                     "bind a sufficiently large Constant Buffer for what the shader expects. "
                     "[ EXECUTION WARNING #351: DEVICE_DRAW_CONSTANT_BUFFER_TOO_SMALL ]")
            self.cbuffer_data[cb.name] = buf.data.tobytes()
        for b in refl.bindings:
            cls, slot = b.register[0], int(b.register[1:])
            if cls == "b":
                continue
            if b.count != 1:
                raise PipelineError(f"{prefix}: {b.name} is an array of {b.count} resources "
                                    f"({b.register}..); resource arrays are not supported yet")
            if cls == "s":
                st = bound.samplers[slot] if slot < SAMPLER_SLOTS else None
                if st is None:
                    warn(f"{prefix}: The {unit} unit expects a Sampler to be set at Slot {slot}, "
                         "but none is bound. This is perfectly valid, as a NULL Sampler maps to "
                         "default Sampler state. However, the developer may not want to rely on "
                         "the defaults. [ EXECUTION WARNING #352: DEVICE_DRAW_SAMPLER_NOT_SET ]")
                    self.resources[b.name] = Sampler()
                else:
                    self.resources[b.name] = st.sampler
            elif cls == "t":
                view = bound.shader_resources[slot] if slot < SHADER_RESOURCE_SLOTS else None
                if view is None:
                    text = (f"{prefix}: The {unit} unit expects a Shader Resource View at Slot "
                            f"{slot} ({b.name}, {b.type}), but none is bound. This is OK, as reads "
                            "of an unbound Shader Resource View are defined to return 0. It is also "
                            "possible the developer knows the data will not be used anyway. This is "
                            "only a problem if the developer actually intended to bind a Shader "
                            "Resource View here. [ EXECUTION WARNING #353: "
                            "DEVICE_DRAW_SHADERRESOURCEVIEW_NOT_SET ]")
                    if strict:
                        raise PipelineError(text + f"  (hlslpy stops here; call "
                                            f"{stage.upper()}SetShaderResources({slot}, ...), or "
                                            "create_device(strict=False) to read zeros.)")
                    warn(text)
                    otype = _object_type(shader, b.name)
                    self.resources[b.name] = (_null_uav(otype, b.name) if _is_buffer(otype)
                                              else _zero_view(b.type))
                    continue
                self.resources[b.name] = _srv_object(prefix, unit, slot, shader, b, view)
            else:
                self._bind_uav(prefix, unit, stage, shader, b, slot, uavs, strict, warn)

    def _bind_uav(self, prefix: str, unit: str, stage: str, shader: Any, b: Any, slot: int,
                  uavs: Sequence[UnorderedAccessView | None] | None, strict: bool, warn: Warn) -> None:
        if uavs is None:
            raise PipelineError(f"{prefix}: {b.name} ({b.type}, register {b.register}) is an "
                                f"unordered access view, but the {unit} stage has no UAV slots: "
                                "Direct3D 11.0 binds UAVs to pixel and compute shaders only.")
        otype = _object_type(shader, b.name)
        uav = uavs[slot] if slot < len(uavs) else None
        if uav is None:
            call = ("OMSetRenderTargetsAndUnorderedAccessViews" if stage == "ps"
                    else f"{stage.upper()}SetUnorderedAccessViews")
            text = (f"{prefix}: The {unit} unit expects an Unordered Access View at Slot {slot} "
                    f"({b.name}, {b.type}), but none is bound. This is OK, as reads of an unbound "
                    "Unordered Access View are defined to return 0 and writes are discarded. It "
                    "is also possible the developer knows the data will not be used anyway. This "
                    "is only a problem if the developer actually intended to bind an Unordered "
                    "Access View here. [ EXECUTION WARNING: DEVICE_UNORDEREDACCESSVIEW_NOT_SET ]")
            if strict:
                raise PipelineError(text + f"  (hlslpy stops here; call {call}(..., {slot}, ...), "
                                    "or create_device(strict=False) to read zeros.)")
            warn(text)
            self.resources[b.name] = _null_uav(otype, b.name)
            return
        try:
            view, finish = uav.shader_view(otype, b.name)
        except ViewBindingError as e:
            raise PipelineError(f"{prefix}: slot u{slot} of the {unit} unit: {e}") from None
        self.resources[b.name] = view
        self._finish.append(finish)

    def finish(self) -> None:
        """After the shader ran: UAV write-backs and hidden counters (once per draw)."""
        for f in self._finish:
            f()
        self._finish.clear()


def _object_type(shader: Any, name: str) -> Any:
    return next(r.type for r in shader.program.resources if r.name == name)


def _is_buffer(otype: Any) -> bool:
    return "Buffer" in otype.kind.value


def _srv_object(prefix: str, unit: str, slot: int, shader: Any, b: Any, view: Any) -> Any:
    """The runtime object of a bound SRV: a texture's TextureView, or a buffer's reader."""
    otype = _object_type(shader, b.name)
    if not _is_buffer(otype):
        _check_view_dimension(prefix, unit, slot, b.type, view)
        return view.texture_view()
    try:
        return view.shader_view(otype, b.name)
    except ViewBindingError as e:
        raise PipelineError(f"{prefix}: slot t{slot} of the {unit} unit: {e}") from None


def _null_uav(otype: Any, name: str) -> Any:
    """What an unbound UAV or buffer SRV is: reads 0, writes are dropped (no elements, all
    out of bounds)."""
    from ..codegen.emit import dt_of
    from ..runtime.buffers import ByteAddressBufferView
    from ..runtime.core import DTYPES

    elem = otype.element if otype.element is not None else T.VectorType(T.ScalarKind.FLOAT, 4)
    kind = otype.kind.value
    if "Structured" in kind:
        from ..runtime.structured import element_dtype, records
        data = records(np.zeros(0, np.uint8), element_dtype(elem))
        return RWStructuredBufferView(data, name=name, element=elem)
    if "ByteAddress" in kind:
        return ByteAddressBufferView(np.zeros(0, np.uint32), name=name)
    dims = {"RWTexture1D": 1, "RWTexture1DArray": 2, "RWTexture2D": 2, "RWTexture2DArray": 3,
            "RWTexture3D": 3}.get(kind, 1)
    k = 4 if kind == "Buffer" else T.component_count(elem)   # Buffer<T> SRVs hand back texels
    shape = (0,) * dims + ((k,) if k > 1 else ())
    return RWTextureView(np.zeros(shape, DTYPES[dt_of(elem)]), dims=dims, name=name)


_DECLARED_DIMENSION = (
    ("TEXTURECUBEARRAY", SrvDimension.TEXTURECUBEARRAY), ("TEXTURECUBE", SrvDimension.TEXTURECUBE),
    ("TEXTURE2DMSARRAY", SrvDimension.TEXTURE2DMSARRAY), ("TEXTURE2DMS", SrvDimension.TEXTURE2DMS),
    ("TEXTURE2DARRAY", SrvDimension.TEXTURE2DARRAY), ("TEXTURE2D", SrvDimension.TEXTURE2D),
    ("TEXTURE1DARRAY", SrvDimension.TEXTURE1DARRAY), ("TEXTURE1D", SrvDimension.TEXTURE1D),
    ("TEXTURE3D", SrvDimension.TEXTURE3D),
)


def _declared_dimension(type_name: str) -> SrvDimension | None:
    t = type_name.upper()
    for prefix, dim in _DECLARED_DIMENSION:
        if t.startswith(prefix):
            return dim
    return None


def _check_view_dimension(prefix: str, unit: str, slot: int, type_name: str, view: Any) -> None:
    want = _declared_dimension(type_name)
    if want is None:
        raise PipelineError(f"{prefix}: {type_name} at t{slot} of the {unit} unit is not a "
                            "texture; buffer views in shaders are not supported yet")
    got = getattr(view, "view_dimension", None)
    if got is not want:
        raise PipelineError(
            f"{prefix}: The Shader Resource View dimension declared in the shader code "
            f"({want.name}) does not match the view type bound to slot {slot} of the {unit} unit "
            f"({got.name if got is not None else type(view).__name__}). This mismatch is invalid "
            "if the shader actually uses the view (e.g. it is not skipped due to shader code "
            "branching). [ EXECUTION ERROR #354: DEVICE_DRAW_VIEW_DIMENSION_MISMATCH ]")


def _zero_view(type_name: str) -> TextureView:
    """What an unbound SRV reads: 0 in every component."""
    dim = _declared_dimension(type_name)
    kind = {SrvDimension.TEXTURE1D: "1d", SrvDimension.TEXTURE1DARRAY: "1d",
            SrvDimension.TEXTURE3D: "3d", SrvDimension.TEXTURECUBE: "cube",
            SrvDimension.TEXTURECUBEARRAY: "cube"}.get(dim, "2d")  # type: ignore[arg-type]
    shape = {"1d": (1, 4), "3d": (1, 1, 1, 4), "2d": (1, 1, 4), "cube": (1, 1, 4)}[kind]
    slices = 6 if kind == "cube" else 1
    data = sampling.TextureData(kind, [[np.zeros(shape, _F32)] for _ in range(slices)],
                                kind="float", array=dim in (SrvDimension.TEXTURE1DARRAY,
                                                            SrvDimension.TEXTURE2DARRAY,
                                                            SrvDimension.TEXTURECUBEARRAY))
    return TextureView(data, name="unbound")


# --------------------------------------------------------------------------------------------
# the draw


def draw(state: PipelineState, call: DrawCall, *, warn: Warn, strict: bool = True,
         depth_cache: dict[Any, tuple[Any, DepthStencilTarget]] | None = None,
         max_quads: int = MAX_QUADS_PER_CHUNK, hidden_surface_removal: bool = True) -> DrawStats:
    """Execute one Draw* call on ``state``; render targets, depth buffer and UAVs change in
    place.

    ``hidden_surface_removal`` skips pixel-shader invocations whose results cannot reach the
    targets (see ``_Visibility``); the targets end up bit-identical either way."""
    api = call.api
    stats = DrawStats()
    vs = state.vs
    if vs is None:
        raise PipelineError(f"ID3D11DeviceContext::{api}: A Vertex Shader is always required "
                            "when drawing, but none is currently bound. [ EXECUTION ERROR #341: "
                            "DEVICE_DRAW_VERTEX_SHADER_NOT_SET ]")
    gs = state.gs
    so_decl = gs.stream_output if gs is not None else None
    if gs is not None and gs.passthrough:
        gs = None                   # stream output of the VS's own outputs: no GS runs (14.2)
    rasterize = so_decl is None or so_decl.rasterized_stream == 0
    vsr = vs.shader.reflection
    layout = state.input_layout
    fetched_inputs = [e for e in vsr.inputs if _sv(e) not in _IA_GENERATED]
    if fetched_inputs and layout is None:
        raise PipelineError(f"ID3D11DeviceContext::{api}: The Vertex Shader expects application "
                            "provided input data (which is to say data other than hardware "
                            "auto-generated values such as VertexID or InstanceID). Therefore an "
                            "Input Assembler object is expected, but none is bound. "
                            "[ EXECUTION ERROR #349: DEVICE_DRAW_INPUTLAYOUT_NOT_SET ]")
    if layout is not None:
        have = {e.key for e in layout.elements}
        for e in fetched_inputs:
            rows = e.type.rows if isinstance(e.type, T.MatrixType) else 1
            for r in range(rows):
                if (e.name.upper(), e.index + r) not in have:
                    raise _linkage_error(
                        api, "Input Assembler - Vertex Shader linkage error: Signatures between "
                        "stages are incompatible. The input stage requires Semantic/Index "
                        f"({e.name},{e.index + r}) as input, but it is not provided by the output "
                        "stage.", 342, "DEVICE_SHADER_LINKAGE_SEMANTICNAME_NOT_FOUND")
    last = gs.shader.reflection if gs is not None else vsr
    last_name = "Geometry Shader" if gs is not None else "Vertex Shader"
    pos_elem = next((e for e in last.outputs if _sv(e) == "SV_POSITION"), None)
    if pos_elem is None and rasterize:
        raise PipelineError(f"ID3D11DeviceContext::{api}: Rasterization requires a system value "
                            "SV_Position output from the last stage before the rasterizer, but the "
                            f"{last_name} does not write one. [ EXECUTION ERROR #362: "
                            "DEVICE_DRAW_POSITION_NOT_PRESENT ]")
    if gs is not None:
        _check_gs_input(api, gs, vsr, state.topology)
    ps = state.ps
    _check_mapped(state, api)
    if call.count == 0 or call.instance_count == 0:
        return stats

    # ---- input assembler (8) ---------------------------------------------------------------
    if call.indexed:
        ib = state.index_buffer
        fmt = ib[1] if ib is not None else Format.R32_UINT
        stream = read_indices(None if ib is None else ib[0].data, fmt, 0 if ib is None else ib[2],
                              call.start, call.count, api=api, on_warning=warn)
        cut = strip_cut_value(fmt)
    else:
        stream = np.arange(call.count, dtype=np.int64)
        cut = None
    prims = assemble(state.topology, stream, restart=call.indexed, cut_value=cut,
                     instance_count=call.instance_count)
    stats.primitives = prims.count
    if prims.count == 0:
        return stats
    # a geometry shader sees every vertex of its primitive, adjacency included (8.15)
    cols = prims.vertices if gs is not None else prims.main_vertices
    n = stream.size
    # One VS invocation per distinct (vertex id, instance): an index repeated in the buffer is
    # shaded once, like a post-transform cache hit (D3D11 leaves reuse to the implementation).
    ids = stream[cols % n] if call.indexed else cols % n
    keys = ((cols // n) << 32) | ids
    used, inverse = np.unique(keys, return_inverse=True)
    local = inverse.reshape(cols.shape)                  # (P, k) rows into the shaded vertices
    vid, inst = used & 0xFFFFFFFF, used >> 32
    base = call.base_vertex if call.indexed else call.start
    if layout is not None:
        regs = fetch_vertices(layout, state.vertex_buffers, vid, inst, call.start_instance,
                              base_vertex=base, api=api, on_warning=warn)
    else:
        regs = {}
        for name, ids in zip(_IA_GENERATED, (vid, inst), strict=True):
            r = np.zeros((vid.size, 4), np.uint32)
            r[:, 0] = ids & 0xFFFFFFFF
            regs[(name, 0)] = r
    vs_in = _vs_inputs(vsr.inputs, regs)

    # ---- vertex shader (9) -------------------------------------------------------------------
    vsb = _Bindings("vs", vs.shader, state.stages["vs"], api, strict, warn)
    nv = int(used.size)
    stats.vertices_shaded = nv
    vs_out = vs.shader.run(vs_in, cbuffer_data=vsb.cbuffer_data, resources=vsb.resources, lanes=nv)
    probe = state.probe
    if probe is not None and hasattr(probe, "vertex_stage"):     # hlslpy.debug.vertex
        probe.vertex_stage(vs.shader, vsb, vs_in, vs_out, stream, used, local, prims)

    # ---- geometry shader (13) ------------------------------------------------------------------
    if gs is None:
        clip_pos = (np.asarray(_output_value(vs_out, pos_elem), _F32).reshape(nv, 4)
                    if pos_elem is not None else np.zeros((nv, 4), _F32))
        geo = _Geometry(prims.kind, "Vertex Shader", list(vsr.outputs), vs_out, nv, clip_pos,
                        local, prims.primitive_id)
    else:
        geo = _geometry_stage(state, gs, vsr, vs_out, nv, local, prims, pos_elem, api, strict,
                              warn, stats)
    if probe is not None and hasattr(probe, "vertex_stage") and probe.geometry(geo):
        return stats                    # the vertex probe has what it needs: no rasterization
    if gs is not None and geo.count == 0:
        return stats

    # ---- stream output (14) --------------------------------------------------------------------
    if so_decl is not None:
        values = {e.semantic: _output_value(geo.values, e) for e in geo.outputs}
        stats.so_primitives_written, stats.so_primitives_needed = so_decl.write(
            state.so_targets, values, geo.local)
    if not rasterize:
        return stats                # D3D11_SO_NO_RASTERIZED_STREAM (or another stream)

    # ---- targets -------------------------------------------------------------------------------
    rtvs = list(state.render_targets)
    dsv = state.depth_stencil_view
    bound = [v for v in rtvs if v is not None] + ([dsv] if dsv is not None else [])
    ds_desc = state.depth_stencil or DepthStencilDesc()
    ps_uavs = ps is not None and any(b.register.startswith("u") for b in ps.shader.reflection.bindings)
    if ps is None and (dsv is None or not (ds_desc.depth_enable or ds_desc.stencil_enable)):
        return stats                    # 15.2: rasterization disabled, nothing observable
    if not bound and not ps_uavs:
        if ps is not None and any(_sv(e) == "SV_TARGET" for e in ps.shader.reflection.outputs):
            warn(f"ID3D11DeviceContext::{api}: The Pixel Shader expects a Render Target View bound "
                 "to slot 0, but none is bound. This is OK, as writes of an unbound Render Target "
                 "View are discarded. It is also possible the developer knows the data will not be "
                 "used anyway. This is only a problem if the developer actually intended to bind a "
                 "Render Target View here. [ EXECUTION WARNING #3146081: "
                 "DEVICE_DRAW_RENDERTARGETVIEW_NOT_SET ]")
        return stats
    if not state.viewports:
        warn(f"ID3D11DeviceContext::{api}: No viewport is set (RSSetViewports was not called), so "
             "the viewport is empty and nothing is rasterized.")
        return stats
    if bound:
        width, height = bound[0].width, bound[0].height
        n_slices = min(v.array_size for v in bound)
    else:
        # 16.11 UAV-only rendering: the viewport (rounded down) sets the rasterized area
        vp0 = state.viewports[0]
        lim = REQ_TEXTURE2D_U_OR_V_DIMENSION
        width = max(0, min(lim, int(np.floor(_F32(vp0.top_left_x) + _F32(vp0.width)))))
        height = max(0, min(lim, int(np.floor(_F32(vp0.top_left_y) + _F32(vp0.height)))))
        n_slices = 1
    rs = state.rasterizer or RasterizerDesc()

    # 15.15: the slice each primitive renders to (out of range of the views: slice 0)
    slice_of = None
    if geo.rt_index is not None and n_slices > 1:
        si = geo.rt_index.astype(np.int64)
        slice_of = np.where(si < n_slices, si, 0)
        if not slice_of.any():
            slice_of = None
    # 15.8.1: the viewport (and scissor rectangle) of each primitive; out of range: 0
    vp_of = np.zeros(geo.count, np.int64)
    if geo.vp_index is not None:
        vi = geo.vp_index.astype(np.int64)
        vp_of = np.where(vi < VIEWPORT_SLOTS, vi, 0)
        unset = vp_of >= len(state.viewports)
        if unset.any():
            warn(f"ID3D11DeviceContext::{api}: {int(unset.sum())} primitive(s) select a viewport "
                 f"(SV_ViewportArrayIndex up to {int(vp_of.max())}) that RSSetViewports did not set "
                 f"({len(state.viewports)} set); they are not rasterized.")
    vp_used = [int(v) for v in np.unique(vp_of) if v < len(state.viewports)]
    ranges = {(state.viewports[v].min_depth, state.viewports[v].max_depth) for v in vp_used}
    depth_range = None
    if len(ranges) > 1:                 # 17.10 clamps to each primitive's own viewport range
        depth_range = (np.array([state.viewports[v].min_depth if v < len(state.viewports) else 0.0
                                 for v in range(VIEWPORT_SLOTS)], _F32)[vp_of],
                       np.array([state.viewports[v].max_depth if v < len(state.viewports) else 1.0
                                 for v in range(VIEWPORT_SLOTS)], _F32)[vp_of])
    vp_main = state.viewports[vp_used[0]] if vp_used else state.viewports[0]

    om_state = OutputMergerState(depth_stencil=ds_desc, stencil_ref=int(state.stencil_ref) & 0xFFFFFFFF,
                                 blend=state.blend or BlendDesc(), blend_factor=state.blend_factor,
                                 sample_mask=int(state.sample_mask),
                                 min_depth=vp_main.min_depth if depth_range is None else 0.0,
                                 max_depth=vp_main.max_depth if depth_range is None else 1.0)
    targets = _SliceTargets(rtvs, dsv, depth_cache)

    # ---- clip, viewport, rasterize (15) --------------------------------------------------------
    pss = (_PixelStage(state, ps, geo, api, strict, warn) if ps is not None else None)
    groups = []
    for v in vp_used:
        sel = np.flatnonzero(vp_of == v) if len(vp_used) > 1 or (vp_of != v).any() else None
        scissor = None
        if rs.scissor_enable:
            scissor = state.scissor_rects[v] if v < len(state.scissor_rects) else (0, 0, 0, 0)
        groups.append(_raster_group(geo, sel, state.viewports[v], rs, scissor, width, height,
                                    dsv, max_quads))
    if not groups:
        return stats
    chunks: Iterator[tuple[Fragments, Any]]
    if len(groups) == 1:
        clipped, frags = groups[0]
        chunks = ((f, clipped) for f in frags)
    else:
        clipped, fr_all = _merge_groups(groups, geo.verts_per_prim)
        chunks = ((_take_quads(fr_all, slice(i, i + max_quads)), clipped)
                  for i in range(0, len(fr_all), max_quads))
    stats.clipped_primitives = sum(len(g[0]) for g in groups)

    # ---- pixel shader (16) and output merger (17), chunk by chunk ---------------------------------
    early = pss is not None and pss.early
    hsr = None
    history = state.history
    if hidden_surface_removal and slice_of is None and depth_range is None:
        hsr = _Visibility.create(pss, targets.colors(0), targets.depth(0), om_state)
    order = 0
    try:
        for fr, clipped in chunks:
            if len(fr) == 0:
                continue
            stats.chunks += 1
            stats.quads += len(fr)
            cov = np.ascontiguousarray(fr.coverage).reshape(-1)
            stats.pixels_covered += int(cov.sum())
            if hsr is not None:
                fr, cov = hsr.visible(fr, cov, width, None if history is None else history.pinned(fr, cov))
                if len(fr) == 0:
                    continue
            stats.quads_shaded += len(fr)
            src = clipped.source[np.asarray(fr.prim)]            # emitted primitive of each quad
            parts = _slice_lanes(None if slice_of is None else slice_of[src])
            colors: list[np.ndarray | None] = []
            depth_out = coverage_out = None
            if history is not None:
                history.rasterized(fr, geo.prim_id[src], cov, order,
                                   None if slice_of is None else slice_of[src])
            if early:
                pre = PixelFragments.from_quads(fr, covered=cov, order_offset=order)
                _clamp_fragment_depth(pre, depth_range, src)
                passed = np.zeros_like(cov)
                for s, lanes in parts:
                    er = (early_depth_stencil if history is None else history.early_depth_stencil)(
                        targets.depth(s), _subset(pre, lanes), om_state)
                    if lanes is None:
                        passed = er.passed
                    else:
                        passed[lanes] = er.passed
                cov = passed
            if pss is not None:
                out = pss.run(fr, clipped, cov)
                colors, depth_out, coverage_out = out.colors, out.depth, out.coverage
                if out.discarded is not None:
                    cov = cov & ~out.discarded
                stats.pixels_shaded += int(cov.sum())
            pf = PixelFragments.from_quads(fr, colors, covered=cov, depth_out=depth_out,
                                           coverage_out=coverage_out, order_offset=order)
            _clamp_fragment_depth(pf, depth_range, src)
            for s, lanes in parts:
                res = (merge if history is None else history.merge)(
                    targets.colors(s), targets.depth(s), _subset(pf, lanes), om_state,
                    depth_stencil_done=early, strict=strict)
                stats.pixels_written += int(res.written.sum())
            order += cov.size
    finally:
        if pss is not None:
            pss.bindings.finish()
        # ---- write back ------------------------------------------------------------------------
        targets.store()
    return stats


class _SliceTargets:
    """The output merger's targets per render-target array slice, made on first use: the RTVs'
    bytes of that slice and the DSV's exact depth/stencil planes (cached across draws)."""

    def __init__(self, rtvs: Sequence[RenderTargetView | None], dsv: DepthStencilView | None,
                 cache: dict[Any, tuple[Any, DepthStencilTarget]] | None):
        self.rtvs, self.dsv, self.cache = list(rtvs), dsv, cache
        self._colors: dict[int, list[ColorTarget | None]] = {}
        self._depth: dict[int, DepthStencilTarget] = {}

    def colors(self, s: int) -> list[ColorTarget | None]:
        if s not in self._colors:
            ts = [None if v is None else ColorTarget(v.target(s), v.format) for v in self.rtvs]
            while ts and ts[-1] is None:
                ts.pop()
            self._colors[s] = ts
        return self._colors[s]

    def depth(self, s: int) -> DepthStencilTarget | None:
        if self.dsv is None:
            return None
        if s not in self._depth:
            self._depth[s] = _depth_target(self.dsv, self.cache, s)
        return self._depth[s]

    def store(self) -> None:
        for v in self.rtvs:
            if v is not None and self._colors:
                v.resource.touch()
        if self.dsv is not None and self._depth:
            store_depth(self.dsv, self._depth, self.cache)


def _slice_lanes(qslice: np.ndarray | None) -> list[tuple[int, np.ndarray | None]]:
    """(slice, lane mask) for each slice a chunk's quads go to; one (0, None) when unsplit."""
    if qslice is None:
        return [(0, None)]
    u = np.unique(qslice)
    if u.size == 1:
        return [(int(u[0]), None)]
    return [(int(s), np.repeat(qslice == s, 4)) for s in u]


def _subset(pf: PixelFragments, lanes: np.ndarray | None) -> PixelFragments:
    """The fragments of ``lanes`` (order keys kept, so rasterization order is unchanged)."""
    if lanes is None:
        return pf
    return PixelFragments(
        x=pf.x[lanes], y=pf.y[lanes], z=pf.z[lanes], front_face=pf.front_face[lanes],
        covered=pf.covered[lanes], order=pf.order[lanes],
        colors=[None if c is None else c[lanes] for c in pf.colors],
        depth_out=None if pf.depth_out is None else pf.depth_out[lanes],
        coverage_out=None if pf.coverage_out is None else pf.coverage_out[lanes])


def _clamp_fragment_depth(pf: PixelFragments, depth_range: tuple[np.ndarray, np.ndarray] | None,
                          src: np.ndarray) -> None:
    """17.10 with several viewports of different depth ranges: clamp each fragment's z (and
    SV_Depth) to its primitive's viewport here; the merger's own clamp to [0, 1] is then exact."""
    if depth_range is None:
        return
    lo, hi = np.repeat(depth_range[0][src], 4), np.repeat(depth_range[1][src], 4)
    pf.z = clamp_depth(pf.z, lo, hi)
    if pf.depth_out is not None:
        pf.depth_out = clamp_depth(pf.depth_out, lo, hi)


def _take_quads(fr: Fragments, idx: Any) -> Fragments:
    return fr.take(idx)


def _raster_group(geo: _Geometry, sel: np.ndarray | None, vp: Viewport, rs: RasterizerDesc,
                  scissor: tuple[int, int, int, int] | None, width: int, height: int,
                  dsv: DepthStencilView | None, max_quads: int) -> tuple[Any, Iterator[Fragments]]:
    """Clip, viewport-transform and rasterize the primitives ``sel`` (all when None) of one
    viewport.  The clipped primitives' ``source`` are indices into all of ``geo``'s."""
    local = geo.local if sel is None else geo.local[sel]
    pos = geo.clip_pos[local]
    kind = geo.kind
    clipped: Any
    if kind == "triangle":
        clipped = clip_triangles(pos, viewport=vp, depth_clip=rs.depth_clip_enable)
        screen = viewport_transform(clipped.pos, vp)
        bias = None
        if rs.depth_bias != 0 or rs.slope_scaled_depth_bias != 0:
            fmt_kind, bits = "unorm", 24
            if dsv is not None:
                dch = format_info(dsv.format).channels[0]
                fmt_kind = "float" if dch.kind.name == "FLOAT" else "unorm"
                bits = dch.bits
            bias = depth_bias(screen[..., 2], max_depth_slope(screen), depth_bias=rs.depth_bias,
                              slope_scaled=rs.slope_scaled_depth_bias, clamp=rs.depth_bias_clamp,
                              depth_format_kind=fmt_kind, unorm_bits=bits)
        cull = rs.cull_mode.raster_name if isinstance(rs.cull_mode, CullMode) else "back"
        frags: Iterator[Fragments]
        if rs.fill_mode is FillMode.WIREFRAME:
            frags = _wireframe_chunks(clipped, screen, width, height, cull, rs, scissor,
                                      vp.scissor_rect(), bias, max_quads)
        else:
            frags = rasterize_triangles_chunks(
                screen, width=width, height=height, cull=cull,
                front_counter_clockwise=rs.front_counter_clockwise, scissor=scissor,
                viewport_rect=vp.scissor_rect(), bias=bias, max_quads=max_quads)
    elif kind == "line":
        clipped = clip_lines(pos, viewport=vp, depth_clip=rs.depth_clip_enable)
        frags = iter([rasterize_lines(viewport_transform(clipped.pos, vp), width=width,
                                      height=height, scissor=scissor,
                                      viewport_rect=vp.scissor_rect(),
                                      mode=line_mode(rs.multisample_enable,
                                                     rs.antialiased_line_enable))])
    else:
        clipped = clip_points(pos[:, 0], depth_clip=rs.depth_clip_enable)
        frags = iter([rasterize_points(viewport_transform(clipped.pos, vp), width=width,
                                       height=height, scissor=scissor,
                                       viewport_rect=vp.scissor_rect())])
    if sel is not None:
        clipped = replace(clipped, source=sel[clipped.source])
    return clipped, frags


def _new_clip_edges(weights: np.ndarray) -> np.ndarray:
    """(Q, 3) bool: the edges (v0 v1, v1 v2, v2 v0) of clipped triangles that the clipper made
    (15.13: "drawing nothing for new edges introduced by the clipper").  An edge is part of an
    original edge exactly when both its ends lie on that edge, i.e. have weight 0 for the same
    original vertex (the one opposite it); clip-plane edges and fan diagonals do not."""
    w = np.asarray(weights)
    zero = w == 0                                                   # (Q, 3 vertices, 3 source)
    a, b = np.array([0, 1, 2]), np.array([1, 2, 0])
    return ~(zero[:, a, :] & zero[:, b, :]).any(axis=2)


def _wireframe_chunks(clipped: ClippedTriangles, screen: np.ndarray, width: int, height: int,
                      cull: str, rs: RasterizerDesc, scissor: tuple[int, int, int, int] | None,
                      viewport_rect: Any, bias: np.ndarray | None,
                      max_quads: int) -> Iterator[Fragments]:
    """D3D11_FILL_WIREFRAME (15.13): the triangles, clipped, depth-biased and culled as in solid
    mode, drawn as a line per surviving piece of an original edge with the aliased line rules
    (3.4.3); each triangle on its own (strips too), so an edge shared by two triangles is drawn
    twice.  In chunks of triangles so memory stays bounded."""
    new_edges = _new_clip_edges(clipped.weights)
    step = max(1, max_quads // 64)
    for t0 in range(0, screen.shape[0], step):
        t1 = min(screen.shape[0], t0 + step)
        fr = rasterize_wireframe(
            screen[t0:t1], width=width, height=height, cull=cull,
            front_counter_clockwise=rs.front_counter_clockwise, scissor=scissor,
            viewport_rect=viewport_rect, bias=None if bias is None else bias[t0:t1],
            skip_edges=new_edges[t0:t1],
            mode=line_mode(rs.multisample_enable, rs.antialiased_line_enable))
        if len(fr):
            yield replace(fr, prim=np.asarray(fr.prim) + t0)


def _merge_groups(groups: list[tuple[Any, Iterator[Fragments]]], verts: int) -> tuple[Any, Fragments]:
    """The quads of several viewports' rasterizations back in rasterization order (4.2): by
    emitted primitive, then clipper output, then the rasterizer's own order."""
    parts, frs, off = [], [], 0
    for clipped, frags in groups:
        frs += [replace(f, prim=np.asarray(f.prim) + off) for f in frags]
        parts.append(clipped)
        off += len(clipped)
    clipped = type(parts[0])(**{f.name: np.concatenate([getattr(c, f.name) for c in parts])
                                for f in fields(parts[0])})
    fr = Fragments.concatenate(frs, verts)
    rank = np.empty(len(clipped), np.int64)
    rank[np.argsort(clipped.source, kind="stable")] = np.arange(len(clipped))
    perm = np.argsort(rank[np.asarray(fr.prim)], kind="stable")
    return clipped, _take_quads(fr, perm)


# --------------------------------------------------------------------------------------------
# the geometry shader stage


@dataclass
class _Geometry:
    """What reaches the rasterizer: the last stage's vertices and the primitives over them.

    ``values`` are the stage's outputs by semantic, (V, ...) per vertex; ``local`` (Q, k) the
    primitives' vertex rows (column 0 the leading vertex, 8.14); ``prim_id`` their
    SV_PrimitiveID; ``rt_index`` / ``vp_index`` the leading vertex's
    SV_RenderTargetArrayIndex / SV_ViewportArrayIndex, None when the stage does not write them."""

    kind: str
    stage: str
    outputs: list[Any]
    values: dict[str, Any]
    nv: int
    clip_pos: np.ndarray
    local: np.ndarray
    prim_id: np.ndarray
    rt_index: np.ndarray | None = None
    vp_index: np.ndarray | None = None

    @property
    def count(self) -> int:
        return int(self.local.shape[0])

    @property
    def verts_per_prim(self) -> int:
        return {"triangle": 3, "line": 2, "point": 1}[self.kind]


_GS_INPUT_OF = {"POINTLIST": "point", "LINELIST": "line", "LINESTRIP": "line",
                "TRIANGLELIST": "triangle", "TRIANGLESTRIP": "triangle",
                "LINELIST_ADJ": "lineadj", "LINESTRIP_ADJ": "lineadj",
                "TRIANGLELIST_ADJ": "triangleadj", "TRIANGLESTRIP_ADJ": "triangleadj"}
_GS_GENERATED = ("SV_PRIMITIVEID", "SV_GSINSTANCEID")


def _check_gs_input(api: str, gs: Any, vsr: Any, topology: PrimitiveTopology) -> None:
    """13.10: the GS's input primitive must be what the IA assembles; its inputs must link."""
    refl = gs.shader.reflection
    if topology is not PrimitiveTopology.UNDEFINED:
        got = _GS_INPUT_OF.get(topology.name)
        if got != refl.gs_input_primitive:
            raise PipelineError(
                f"ID3D11DeviceContext::{api}: The Geometry Shader expects input primitives of type "
                f"'{refl.gs_input_primitive}', but the Input Assembler's topology "
                f"{topology.d3d11_name} produces '{got}' primitives. [ EXECUTION ERROR #360: "
                "DEVICE_DRAW_GS_INPUT_PRIMITIVE_MISMATCH ]")
    outs = {_key(e): e for e in vsr.outputs}
    for e in refl.inputs:
        if _sv(e) not in _GS_GENERATED:
            _link(api, "Vertex Shader - Geometry Shader", outs, e)


def _put_path(d: dict[str, Any], path: Sequence[str], value: Any) -> None:
    for p in path[:-1]:
        d = d.setdefault(p, {})
    d[path[-1]] = value


def _geometry_stage(state: PipelineState, gs: Any, vsr: Any, vs_out: dict[str, Any], nv: int,
                    local: np.ndarray, prims: Primitives, pos_elem: Any, api: str, strict: bool,
                    warn: Warn, stats: DrawStats) -> _Geometry:
    """Run the GS over every input primitive (times its instance count) at once and assemble
    what it emits (13.2-13.7)."""
    sh = gs.shader
    refl = sh.reflection
    inst = int((sh.program.attributes.get("instance") or [1])[0])
    if not 1 <= inst <= GS_MAX_INSTANCE_COUNT:
        raise PipelineError(f"ID3D11DeviceContext::{api}: [instance({inst})] is outside 1.."
                            f"{GS_MAX_INSTANCE_COUNT} (D3D11_GS_MAX_INSTANCE_COUNT)")
    p = prims.count
    lanes = p * inst
    outs = {_key(e): e for e in vsr.outputs}
    inputs: dict[str, Any] = {}
    for e in refl.inputs:
        sv = _sv(e)
        if sv == "SV_PRIMITIVEID":
            v: Any = np.repeat(prims.primitive_id, inst)
        elif sv == "SV_GSINSTANCEID":
            v = np.tile(np.arange(inst, dtype=np.uint32), p)
        else:
            src = outs[_key(e)]
            val = np.asarray(_output_value(vs_out, src))
            shape = _elem_shape(e)
            flat = val.reshape(nv, -1)[:, :_components(e)]
            v = flat.reshape((nv,) + shape)[local]               # (P, vertices) + shape
            if inst > 1:
                v = np.repeat(v, inst, axis=0)
        if e.component_type == "int32" and v.dtype == np.uint32:
            v = v.view(np.int32)
        _put_path(inputs, e.path, v)
    gsb = _Bindings("gs", sh, state.stages["gs"], api, strict, warn)
    so = sh.run_geometry(inputs, cbuffer_data=gsb.cbuffer_data, resources=gsb.resources,
                         lanes=lanes)
    if state.probe is not None and hasattr(state.probe, "geometry_stage"):   # hlslpy.debug.vertex
        state.probe.geometry_stage(sh, gsb, inputs, so, inst)
    stats.gs_invocations = lanes
    stats.gs_primitives = int(len(so.primitives))
    values: dict[str, Any] = {}
    for e in refl.outputs:
        key = ".".join("m_" + part for part in e.path[1:])
        if key in so.vertices:
            values[e.semantic] = so.vertices[key]
    kind = so.kind
    vcount = int(next(iter(so.vertices.values())).shape[0]) if so.vertices else 0
    primitives = np.asarray(so.primitives, np.int64).reshape(-1, {"triangle": 3, "line": 2,
                                                                   "point": 1}[kind])
    if vcount == 0 or primitives.shape[0] == 0:
        return _Geometry(kind, "Geometry Shader", list(refl.outputs), values, 0,
                         np.zeros((0, 4), _F32), primitives, np.zeros(0, np.uint32))
    clip_pos = (np.asarray(values[pos_elem.semantic], _F32).reshape(vcount, 4)
                if pos_elem is not None else np.zeros((vcount, 4), _F32))
    lead = primitives[:, 0]

    def per_primitive(sv: str) -> np.ndarray | None:
        e = next((o for o in refl.outputs if _sv(o) == sv), None)
        if e is None or e.semantic not in values:
            return None
        a = np.asarray(values[e.semantic]).reshape(vcount)[lead]
        return a.view(np.uint32) if a.dtype.itemsize == 4 else a.astype(np.uint32)

    src_prim = np.asarray(so.source, np.int64) // inst
    return _Geometry(kind, "Geometry Shader", list(refl.outputs), values, vcount, clip_pos,
                     primitives, prims.primitive_id[src_prim],
                     per_primitive("SV_RENDERTARGETARRAYINDEX"),
                     per_primitive("SV_VIEWPORTARRAYINDEX"))


# --------------------------------------------------------------------------------------------
# compute (18)


def dispatch(state: PipelineState, groups: tuple[int, int, int], *, warn: Warn,
             strict: bool = True) -> None:
    """Dispatch(ThreadGroupCountX, Y, Z) with the compute stage's bindings; UAVs change in place."""
    api = "Dispatch"
    cs = state.cs
    if cs is None:
        raise PipelineError(f"ID3D11DeviceContext::{api}: A Compute Shader is always required when "
                            "calling Dispatch, but none is currently bound.")
    for axis, g in zip("XYZ", groups, strict=True):
        if not 0 <= g <= 65535:
            raise PipelineError(f"ID3D11DeviceContext::{api}: ThreadGroupCount{axis} ({g}) must be "
                                "at most 65535 (D3D11_CS_DISPATCH_MAX_THREAD_GROUPS_PER_DIMENSION).")
    _check_mapped(state, api, ("cs",))
    if 0 in groups:
        return
    st = state.stages["cs"]
    b = _Bindings("cs", cs.shader, st, api, strict, warn, uavs=st.unordered_access_views)
    try:
        cs.shader.dispatch(*groups, resources=b.resources, cbuffer_data=b.cbuffer_data)
    finally:
        b.finish()


def store_depth(dsv: DepthStencilView, targets: dict[int, DepthStencilTarget] | DepthStencilTarget,
                cache: dict[Any, tuple[Any, DepthStencilTarget]] | None) -> None:
    """After the merger changed ``targets`` (view slice -> planes): the DSV's resource changed;
    the bytes are written when next read (Texture.defer_write), and the next draw reuses the
    planes directly."""
    tex = dsv.resource
    if isinstance(targets, DepthStencilTarget):
        targets = {0: targets}
    tex.touch()
    for s, target in targets.items():
        idx = tex.subresource_index(dsv.mip_slice, dsv.first_array_slice + s)
        if cache is None:
            tex.storage(idx)[...] = target.to_bytes()
            continue

        def write(idx: int = idx, target: DepthStencilTarget = target) -> None:
            tex.storage(idx)[...] = target.to_bytes()

        tex.defer_write(idx, write)
        cache[(id(tex), idx)] = (_ds_key(dsv), target)


class _Visibility:
    """Hidden-surface removal that cannot change the result (16.12.2: an implementation may
    skip "unnecessary" pixel-shader invocations as long as the outcome is the one of running
    them all and testing afterwards).

    It applies when the final value of a pixel is the output of a single fragment, which is
    known from the depth alone: the shader writes no depth or coverage and cannot discard, no
    blending, no stencil, no alpha-to-coverage, no UAVs.  Then, per pixel, only the fragment
    the depth test lets through *last* matters: with depth writes and LESS (LESS_EQUAL) the
    nearest one, first (last) among equals; GREATER / GREATER_EQUAL the farthest; without a
    depth test (or with ALWAYS) the last one; with the test but no depth writes, the last one
    that passes against the stored depth.  Quads with no such fragment are not shaded; the
    others run with every lane, the rest as helpers, so derivatives are unchanged.  Each
    chunk is judged against the depth buffer as earlier chunks left it.
    """

    def __init__(self, mode: str, first: bool, ds: DepthStencilTarget | None,
                 state: OutputMergerState):
        self.mode, self.first, self.ds, self.state = mode, first, ds, state

    @classmethod
    def create(cls, pss: _PixelStage | None, targets: Sequence[ColorTarget | None],
               ds: DepthStencilTarget | None, state: OutputMergerState) -> _Visibility | None:
        if (pss is None or pss.early or pss.can_discard or pss.writes_depth or pss.writes_coverage
                or pss.has_uavs):
            return None
        blend = state.blend
        if blend.alpha_to_coverage_enable or not state.sample_mask & 1:
            return None
        for slot, t in enumerate(targets):
            if t is not None and slot in pss.written_slots and blend.for_slot(slot).blend_enable:
                return None
        desc = state.depth_stencil
        if ds is not None and desc.stencil_enable and ds.stencil is not None:
            return None
        if ds is None or not desc.depth_enable:
            return cls("last", False, None, state)
        f = desc.depth_func
        if desc.depth_write_mask is not DepthWriteMask.ALL or ds.read_only_depth:
            return cls("static", False, ds, state)
        table = {ComparisonFunc.LESS: ("min", True), ComparisonFunc.LESS_EQUAL: ("min", False),
                 ComparisonFunc.GREATER: ("max", True), ComparisonFunc.GREATER_EQUAL: ("max", False),
                 ComparisonFunc.ALWAYS: ("last", False), ComparisonFunc.NEVER: ("never", False)}
        if f not in table:
            return None
        mode, first = table[f]
        return cls(mode, first, ds, state)

    def visible(self, fr: Fragments, cov: np.ndarray, width: int,
                pinned: np.ndarray | None = None) -> tuple[Fragments, np.ndarray]:
        """The quads that hold a surviving fragment, and their lanes' coverage; the quads of
        ``pinned`` lanes (the traced pixel, helper lanes too) are kept whatever their fate, a
        covered pinned lane staying covered."""
        keep = cov.copy()
        if self.mode == "never":
            keep[:] = False
        elif self.mode == "last" and self._no_overdraw(fr, keep):
            return self._select(fr, keep)                  # every fragment is its pixel's last
        elif keep.any():
            idx = np.flatnonzero(keep)
            every = idx.size == keep.size                  # no gathers needed
            x = np.ascontiguousarray(fr.x).reshape(-1)
            y = np.ascontiguousarray(fr.y).reshape(-1)
            x = (x if every else x[idx]).astype(np.int64)
            y = (y if every else y[idx]).astype(np.int64)
            pix = y * width + x
            size = int(pix.max()) + 1
            single = one_per_pixel(pix, size)              # no overdraw here
            if single and self.mode in ("last", "min", "max"):
                if self.mode != "last":            # only the test against stored depth is left
                    ds = self.ds
                    assert ds is not None
                    z = np.ascontiguousarray(fr.z).reshape(-1)[idx]
                    zq = prepare_depth(z, ds.format, self.state.min_depth, self.state.max_depth)
                    keep[idx] = self.state.depth_stencil.depth_func.apply(zq, ds.depth[y, x])
                return self._select(fr, keep, pinned, cov)
            if self.mode in ("min", "max", "static"):
                ds = self.ds
                assert ds is not None
                st = self.state
                z = np.ascontiguousarray(fr.z).reshape(-1)[idx]
                zq = prepare_depth(z, ds.format, st.min_depth, st.max_depth)
                passed = st.depth_stencil.depth_func.apply(zq, ds.depth[y, x])
                idx, pix, zq = idx[passed], pix[passed], zq[passed]
                if self.mode != "static" and idx.size:
                    key = zq if self.mode == "min" else -zq
                    best = np.full(size, np.inf)
                    np.minimum.at(best, pix, key)
                    ext = key == best[pix]
                    idx, pix = idx[ext], pix[ext]
            if idx.size:
                order = idx if self.first else -idx
                pick = np.full(size, np.iinfo(np.int64).max)
                np.minimum.at(pick, pix, order)
                idx = idx[pick[pix] == order]
            keep[:] = False
            keep[idx] = True
        return self._select(fr, keep, pinned, cov)

    @staticmethod
    def _no_overdraw(fr: Fragments, keep: np.ndarray) -> bool:
        """No two kept lanes share a pixel, judged on the quads: lanes of quads at different
        positions never do, so only quads whose position repeats are compared lane by lane."""
        qx = np.asarray(fr.quad_x).astype(np.int64) >> 1
        qy = np.asarray(fr.quad_y).astype(np.int64) >> 1
        key = qy * (int(qx.max(initial=0)) + 1) + qx
        if one_per_pixel(key):
            return True
        repeated = np.bincount(key)[key] > 1
        lanes = keep.reshape(-1, 4)[repeated]
        slots = (key[repeated][:, None] * 4 + np.arange(4))[lanes]
        return one_per_pixel(slots)

    @staticmethod
    def _select(fr: Fragments, keep: np.ndarray, pinned: np.ndarray | None = None,
                cov: np.ndarray | None = None) -> tuple[Fragments, np.ndarray]:
        held = keep
        if pinned is not None and cov is not None:
            held = keep | pinned
            keep = keep | (pinned & cov)                 # a pinned helper lane stays a helper
        quads = held.view(np.uint32) != 0                # a quad's 4 lanes as one word
        if quads.all():
            return fr, keep
        return fr.take(quads), keep.reshape(-1, 4)[quads].reshape(-1)


def _ds_key(dsv: DepthStencilView) -> Any:
    return (dsv.resource.version, dsv.format)


def _depth_target(dsv: DepthStencilView, cache: dict[Any, tuple[Any, DepthStencilTarget]] | None,
                  array_slice: int = 0) -> DepthStencilTarget:
    """One slice of the DSV as the merger's exact depth/stencil planes (reused while the
    resource is unchanged)."""
    from .resources import DsvFlag

    ro_d = bool(dsv.flags & DsvFlag.READ_ONLY_DEPTH)
    ro_s = bool(dsv.flags & DsvFlag.READ_ONLY_STENCIL)
    tex = dsv.resource
    idx = tex.subresource_index(dsv.mip_slice, dsv.first_array_slice + array_slice)
    if cache is not None:
        hit = cache.get((id(tex), idx))
        if hit is not None and hit[0] == _ds_key(dsv):
            t = hit[1]
            t.read_only_depth, t.read_only_stencil = ro_d, ro_s
            return t
    return DepthStencilTarget.from_bytes(dsv.format, dsv.target(array_slice), read_only_depth=ro_d,
                                         read_only_stencil=ro_s)


def depth_target(dsv: DepthStencilView, cache: dict[Any, tuple[Any, DepthStencilTarget]] | None,
                 array_slice: int = 0) -> DepthStencilTarget:
    """The merger's view of a DSV slice (cached while the resource is unchanged)."""
    return _depth_target(dsv, cache, array_slice)


def _check_mapped(state: PipelineState, api: str, stages: Sequence[str] = ("vs", "gs", "ps")) -> None:
    res: list[Any] = []
    if "vs" in stages:
        res += [b.buffer for b in state.vertex_buffers if b is not None]
        if state.index_buffer is not None:
            res.append(state.index_buffer[0])
        res += [v.resource for v in state.render_targets if v is not None]
        res += [v.resource for v in state.om_uavs if v is not None]
        if state.depth_stencil_view is not None:
            res.append(state.depth_stencil_view.resource)
    for name in stages:
        st = state.stages[name]
        res += [b for b in st.constant_buffers if b is not None]
        res += [v.resource for v in st.shader_resources if v is not None]
        res += [v.resource for v in st.unordered_access_views if v is not None]
    for r in res:
        if getattr(r, "mapped", None):
            raise PipelineError(f"ID3D11DeviceContext::{api}: A resource bound to the pipeline "
                                f"({r!r}) is currently mapped; call Unmap before drawing. "
                                "[ EXECUTION ERROR #364: DEVICE_DRAW_BOUND_RESOURCE_MAPPED ]")


def _vs_inputs(inputs: Sequence[Any], regs: dict[tuple[str, int], np.ndarray]) -> dict[str, Any]:
    """Vertex-shader arguments by semantic from the fetched registers (V, 4): scalars (V,),
    vectors (V, k), matrices (V, rows, cols) from consecutive semantic indices."""
    out: dict[str, Any] = {}
    for e in inputs:
        name, index = _key(e)
        sv = _sv(e)
        if sv in _IA_GENERATED:
            v = regs[(sv, 0)][:, 0]
            out[e.semantic] = v.view(np.int32) if e.component_type == "int32" else v
            continue
        t = e.type
        if isinstance(t, T.MatrixType):
            out[e.semantic] = np.stack([regs[(name, index + r)][:, : t.cols] for r in range(t.rows)],
                                       axis=1)
        else:
            shape = _elem_shape(e)
            reg = regs[(name, index)]
            out[e.semantic] = reg[:, 0] if shape == () else reg[:, : shape[0]]
    return out


# --------------------------------------------------------------------------------------------
# pixel stage: interpolation and the pixel shader


@dataclass
class _PSOut:
    colors: list[np.ndarray | None]
    depth: np.ndarray | None
    coverage: np.ndarray | None
    discarded: np.ndarray | None


@dataclass
class _Attr:
    """One pixel-shader input and where it comes from."""

    elem: Any
    kind: str                  # "position", "front", "primid", "zero", "coverage", "linear",
    #                            "noperspective", "constant", "unread"
    shape: tuple[int, ...] = ()
    column: int = 0            # first column in the stacked vertex-output array of its mode
    width: int = 0


class _PixelStage:
    """Links the last geometry stage's outputs to the PS inputs once per draw, then shades
    chunk after chunk."""

    def __init__(self, state: PipelineState, ps: Any, geo: _Geometry, api: str, strict: bool,
                 warn: Warn):
        self.shader = ps.shader
        self.state = state
        refl = ps.shader.reflection
        self.early = bool(getattr(refl, "early_depth_stencil", False))
        self.bindings = _Bindings("ps", ps.shader, state.stages["ps"], api, strict, warn,
                                  uavs=state.om_uavs)
        self.geo = geo
        self.local = geo.local
        self.leading = geo.local[:, 0]      # column 0 is the leading vertex (8.14, 13.4)
        outputs = {_key(e): e for e in geo.outputs}
        stacks: dict[str, list[np.ndarray]] = {"linear": [], "noperspective": [], "constant": []}
        widths = {"linear": 0, "noperspective": 0, "constant": 0}
        self.attrs: list[_Attr] = []
        nv = geo.nv
        # Inputs the code never reads are not computed (a uniform zero stands in) -- except
        # for the debugger's probe, which shows every input of the traced pixel.
        read = read_paths(ps.shader.program) if state.probe is None else None
        for e in refl.inputs:
            sv = _sv(e)
            shape = _elem_shape(e)
            unread = read is not None and not is_read(e, read)
            if unread and sv in ("SV_POSITION", "SV_ISFRONTFACE"):     # rasterizer-made
                self.attrs.append(_Attr(e, "unread", shape))
                continue
            if sv == "SV_POSITION":
                self.attrs.append(_Attr(e, "position", shape))
                continue
            if sv == "SV_ISFRONTFACE":
                self.attrs.append(_Attr(e, "front", shape))
                continue
            if sv == "SV_PRIMITIVEID" and _key(e) not in outputs:
                # generated (8.17); behind a GS that does not write it: its input primitive's
                self.attrs.append(_Attr(e, "primid", shape))
                continue
            if sv in ("SV_RENDERTARGETARRAYINDEX", "SV_VIEWPORTARRAYINDEX") and _key(e) not in outputs:
                self.attrs.append(_Attr(e, "zero", shape))     # 15.15 / 15.8.1 defaults
                continue
            if sv == "SV_SAMPLEINDEX":
                self.attrs.append(_Attr(e, "zero", shape))
                continue
            if sv == "SV_COVERAGE":
                self.attrs.append(_Attr(e, "coverage", shape))
                continue
            src = _link(api, f"{geo.stage} - Pixel Shader", outputs, e)
            if unread:
                self.attrs.append(_Attr(e, "unread", shape))
                continue
            k = _components(e)
            mods = {m.lower() for m in getattr(e, "interpolation", ()) or ()}
            if e.component_type != "float32" or "nointerpolation" in mods:
                mode = "constant"        # 16.4: the leading vertex's bits, untouched
            elif "noperspective" in mods:
                mode = "noperspective"
            else:
                mode = "linear"
            val = np.asarray(_output_value(geo.values, src))
            flat = val.reshape(nv, -1)[:, :k]
            if mode != "constant":
                flat = flat.astype(_F32, copy=False)
            stacks[mode].append(flat)
            self.attrs.append(_Attr(e, mode, shape, widths[mode], k))
            widths[mode] += k
        self.vertex_data: dict[str, np.ndarray | None] = {}
        for mode, parts in stacks.items():
            if not parts:
                self.vertex_data[mode] = None
            elif mode == "constant":
                self.vertex_data[mode] = np.concatenate([p.view(np.uint32) if p.dtype.itemsize == 4
                                                         else p.astype(np.uint32) for p in parts], axis=1)
            else:
                self.vertex_data[mode] = np.ascontiguousarray(np.concatenate(parts, axis=1))
        self.outputs = list(refl.outputs)
        svs = {_sv(e) for e in self.outputs}
        self.writes_depth = bool(svs & {"SV_DEPTH", "SV_DEPTHGREATEREQUAL", "SV_DEPTHLESSEQUAL"})
        self.writes_coverage = "SV_COVERAGE" in svs
        self.written_slots = {e.index for e in self.outputs if _sv(e) == "SV_TARGET"}
        # discard and clip() compile to R.discard; unreachable code only makes this conservative
        self.can_discard = "R.discard(" in ps.shader.module.source
        self.has_uavs = any(b.register.startswith("u") for b in refl.bindings)

    def _interpolate(self, values: np.ndarray, verts: np.ndarray, bary: np.ndarray) -> np.ndarray:
        """sum_k bary[:, :, k] * values[verts[:, k]] -> (4N, K) float32, in lane order."""
        # One contiguous (4, N) weight plane per vertex: numpy's inner loops are slow on a
        # trailing axis of 1-4 values, and the rasterizer's barycentrics are lane-major (V, 4, N)
        # underneath (no copy then); only the sums go into lane order.  Same float32 products
        # summed in the same order, so the same bits.
        nq, nk = verts.shape
        planes = np.ascontiguousarray(bary.transpose(2, 1, 0))
        at = [np.ascontiguousarray(verts[:, k]) for k in range(nk)]
        columns = np.ascontiguousarray(values.T)                       # (K, vertices)
        out = np.empty((nq, 4, values.shape[1]), values.dtype)
        for c in range(values.shape[1]):
            acc = planes[0] * columns[c].take(at[0])
            for k in range(1, nk):
                acc += planes[k] * columns[c].take(at[k])
            out[:, :, c] = acc.T
        return out.reshape(nq * 4, -1)

    def run(self, fr: Fragments, clipped: Any, covered: np.ndarray) -> _PSOut:
        nq = len(fr)
        n = nq * 4
        q = np.asarray(fr.prim)
        if isinstance(clipped, ClippedTriangles | ClippedLines):
            src = clipped.source[q]
            lin = nop = None
            if self.vertex_data["linear"] is not None:
                lin = to_source_barycentrics(fr.bary, q, clipped.weights)
            if self.vertex_data["noperspective"] is not None:
                nop = to_source_barycentrics(fr.bary_screen, q, clipped.weights_noperspective)
        else:                                               # points: the vertex's own values
            src = clipped.source[q]
            lin = nop = np.ones((nq, 4, 1), _F32)
        verts = np.take(self.local, src, axis=0)                  # (N, V): faster than [src]
        inputs: dict[str, Any] = {}
        cache: dict[str, np.ndarray] = {}
        for a in self.attrs:
            e = a.elem
            if a.kind == "unread":
                val = np.zeros(a.shape, _F32)           # uniform: nothing per lane to make
            elif a.kind == "position":
                x = np.ascontiguousarray(fr.x).reshape(-1).astype(_F32) + _F32(0.5)
                y = np.ascontiguousarray(fr.y).reshape(-1).astype(_F32) + _F32(0.5)
                val = np.stack([x, y, np.ascontiguousarray(fr.z).reshape(-1),
                                np.ascontiguousarray(fr.w).reshape(-1)], axis=1)
                val = val[:, : a.shape[0]] if a.shape else val[:, 0]
            elif a.kind == "front":
                val = np.repeat(np.asarray(fr.front_face), 4)
            elif a.kind == "primid":
                val = np.repeat(self.geo.prim_id[src], 4)
            elif a.kind == "zero":
                val = np.zeros((n,) + a.shape, np.uint32)
            elif a.kind == "coverage":
                val = covered.astype(np.uint32)
            else:
                if a.kind not in cache:
                    data = self.vertex_data[a.kind]
                    assert data is not None
                    if a.kind == "constant":
                        cache[a.kind] = np.repeat(data[verts[:, 0]], 4, axis=0)
                    else:
                        cache[a.kind] = self._interpolate(data, verts, lin if a.kind == "linear" else nop)
                block = cache[a.kind][:, a.column:a.column + a.width]
                if a.kind == "constant":
                    dt = {"float32": _F32, "int32": np.int32}.get(e.component_type, np.uint32)
                    block = block.view(dt)
                val = block[:, 0] if a.shape == () else block.reshape((n,) + a.shape)
            inputs[e.semantic] = val
        probe = self.state.probe
        outs = None
        if probe is not None:
            probe.record(self, fr, inputs, covered)
            if not self.has_uavs and hasattr(probe, "shade"):
                # the pixel probe runs the quads traced and hands back their outputs, so the
                # shader runs once per question (a PS with UAVs runs here: its accesses are
                # ordered across the draw's quads and attributed by pixel history)
                outs = probe.shade(self, inputs, n)
        if outs is None:
            outs = self.shader.run(inputs, cbuffer_data=self.bindings.cbuffer_data,
                                   resources=self.bindings.resources, lanes=n, quads=True,
                                   live=covered if self.has_uavs else None,
                                   watch=None if self.state.history is None or not self.has_uavs
                                   else self.state.history.watch(fr, self.shader, self.bindings.resources))
        colors: list[np.ndarray | None] = [None] * RENDER_TARGET_SLOTS
        depth = coverage = None
        for e in self.outputs:
            sv = _sv(e)
            v = np.asarray(_output_value(outs, e))
            if sv == "SV_TARGET":
                colors[e.index] = v.reshape(n, -1)
            elif sv == "SV_DEPTH":
                depth = v.reshape(n).astype(_F32)
            elif sv == "SV_DEPTHGREATEREQUAL":        # 16.9.3.1: max with the rasterizer depth
                depth = np.fmax(v.reshape(n).astype(_F32), np.ascontiguousarray(fr.z).reshape(-1))
            elif sv == "SV_DEPTHLESSEQUAL":
                depth = np.fmin(v.reshape(n).astype(_F32), np.ascontiguousarray(fr.z).reshape(-1))
            elif sv == "SV_COVERAGE":
                coverage = v.reshape(n).astype(np.uint32)
        if fr.alpha is not None and colors and colors[0] is not None and colors[0].shape[1] == 4 \
                and colors[0].dtype == _F32:
            # 3.4.4: alpha-antialiased lines multiply their coverage into o0.a (with fewer
            # components or an integer o0 the spec leaves the result undefined: unchanged here)
            o0 = np.array(colors[0], _F32)
            o0[:, 3] *= np.ascontiguousarray(fr.alpha).reshape(-1)
            colors[0] = o0
        while colors and colors[-1] is None:
            colors.pop()
        disc = outs.get("discarded")
        return _PSOut(colors, depth, coverage, None if disc is None else np.asarray(disc, bool))
