"""``Device`` and ``DeviceContext``: ID3D11Device / ID3D11DeviceContext in Python.

Method names are the C++ ones in snake_case with the same arguments in the same order, so the
book's setup code translates line by line::

    device, context = hlslpy.create_device()
    vb = device.create_buffer(BufferDesc(byte_width, Usage.DYNAMIC, BindFlag.VERTEX_BUFFER,
                                         CpuAccessFlag.WRITE), SubresourceData(vertices))
    context.ia_set_vertex_buffers(0, [vb], [stride], [offset])
    context.draw_indexed(3, 0, 0)

The slot-setting methods also take the C++ count argument (``vs_set_constant_buffers(0, 1,
[cb])``); it must agree with the list.  The initial state is D3D11's (ClearState): no shaders,
no views bound, topology UNDEFINED, the default rasterizer (solid, cull back), depth-stencil
(depth test LESS, writes on) and blend (off) states, blend factor (1, 1, 1, 1), sample mask
0xffffffff, no viewport.

Part 2 of the pipeline adds the geometry shader (GSSetShader and its bindings), render-target
arrays and cube maps (SV_RenderTargetArrayIndex, SV_ViewportArrayIndex with several
viewports), UAVs for pixel shaders (OMSetRenderTargetsAndUnorderedAccessViews, whose UAV slots
continue the RTV numbering) and the compute stage (CSSet*, Dispatch), with
ClearUnorderedAccessViewUint/Float.

Debug-layer *errors* raise PipelineError; *warnings* (reads of unbound slots that D3D11 defines
to return 0, vertex buffers too small, ...) go to ``messages`` and to Python's ``warnings`` as
``PipelineWarning``.  ``strict`` (the default) also raises when a shader reads a constant
buffer or shader resource that is not bound, which D3D11 only warns about: it is nearly always
a bug in a student's program.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..runtime.resources import Sampler
from ..shader import Shader
from ..shader import compile as compile_shader
from . import draw as _draw
from .clip import Viewport
from .errors import PipelineError
from .formats import Format, encode, format_info
from .ia import InputElementDesc, InputLayout, PrimitiveTopology, VertexBufferBinding
from .output_merger import (
    ClearFlag,
    ColorTarget,
    DepthStencilTarget,
    clear_depth_stencil,
    clear_render_target,
)
from .resources import (
    BindFlag,
    Buffer,
    BufferDesc,
    CpuAccessFlag,
    DepthStencilView,
    DepthStencilViewDesc,
    DsvFlag,
    MappedSubresource,
    MapType,
    RenderTargetView,
    RenderTargetViewDesc,
    Resource,
    ShaderResourceView,
    ShaderResourceViewDesc,
    Texture,
    Texture1D,
    Texture1DDesc,
    Texture2D,
    Texture2DDesc,
    Texture3D,
    Texture3DDesc,
    UnorderedAccessView,
    UnorderedAccessViewDesc,
    Usage,
    _flags,
    dsv_hazard,
    generate_mips,
    update_subresource,
)
from .states import BlendDesc, DepthStencilDesc, RasterizerDesc, SamplerDesc
from .stream_output import SO_BUFFER_SLOT_COUNT, StreamOutputDecl

__all__ = [
    "Device", "DeviceContext", "PipelineWarning", "create_device",
    "VertexShader", "PixelShader", "GeometryShader", "ComputeShader",
    "KEEP_RENDER_TARGETS_AND_DEPTH_STENCIL", "KEEP_UNORDERED_ACCESS_VIEWS",
    "SamplerState", "RasterizerState", "DepthStencilState", "BlendState",
]


KEEP_RENDER_TARGETS_AND_DEPTH_STENCIL = 0xFFFFFFFF   # D3D11_KEEP_RENDER_TARGETS_AND_DEPTH_STENCIL
KEEP_UNORDERED_ACCESS_VIEWS = 0xFFFFFFFF             # D3D11_KEEP_UNORDERED_ACCESS_VIEWS


class PipelineWarning(UserWarning):
    """A debug-layer warning: legal D3D11 usage that is probably not what was meant."""


# --------------------------------------------------------------------------------------------
# shader and state objects


class _ShaderObject:
    stage = ""
    label = ""
    msg: tuple[int | None, str] = (0, "")

    def __init__(self, shader: Shader | str | os.PathLike, entry: str = "main"):
        api = f"ID3D11Device::Create{self.label}"
        if not isinstance(shader, Shader):
            shader = compile_shader(shader, entry=entry, profile=f"{self.stage}_5_0")
        if shader.stage != self.stage:
            num = f"#{self.msg[0]}: " if self.msg[0] is not None else ""
            raise PipelineError(f"{api}: Shader is not a {self.stage} shader (it is "
                                f"{shader.profile}, entry '{shader.entry}'). [ STATE_CREATION ERROR "
                                f"{num}{self.msg[1]} ]")
        self.shader = shader

    @property
    def reflection(self) -> Any:
        return self.shader.reflection

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.shader!r}>"


class VertexShader(_ShaderObject):
    """ID3D11VertexShader."""

    stage, label, msg = "vs", "VertexShader", (167, "CREATEVERTEXSHADER_INVALIDSHADERTYPE")


class PixelShader(_ShaderObject):
    """ID3D11PixelShader."""

    stage, label, msg = "ps", "PixelShader", (193, "CREATEPIXELSHADER_INVALIDSHADERTYPE")


class GeometryShader(_ShaderObject):
    """ID3D11GeometryShader.  ``stream_output`` is the declaration given to
    CreateGeometryShaderWithStreamOutput; ``passthrough`` marks one made from a vertex
    shader's bytecode (stream output of the VS outputs, no geometry shader runs)."""

    stage, label, msg = "gs", "GeometryShader", (170, "CREATEGEOMETRYSHADER_INVALIDSHADERTYPE")
    stream_output: StreamOutputDecl | None = None
    passthrough = False

    @classmethod
    def with_stream_output(cls, shader: Shader | str | os.PathLike, entries: Sequence[Any],
                           strides: Sequence[int] | None, rasterized_stream: int) -> GeometryShader:
        if not isinstance(shader, Shader):
            shader = compile_shader(shader, profile="gs_5_0")
        if shader.stage not in ("gs", "vs"):
            raise PipelineError("ID3D11Device::CreateGeometryShaderWithStreamOutput: the bytecode "
                                f"must be a geometry or vertex shader, not {shader.profile}. "
                                "[ STATE_CREATION ERROR #173: "
                                "CREATEGEOMETRYSHADERWITHSTREAMOUTPUT_INVALIDSHADERTYPE ]")
        gs = cls.__new__(cls)
        gs.shader = shader
        gs.passthrough = shader.stage == "vs"
        gs.stream_output = StreamOutputDecl.create(entries, strides, rasterized_stream,
                                                   shader.reflection.outputs)
        return gs


class ComputeShader(_ShaderObject):
    """ID3D11ComputeShader."""

    stage, label, msg = "cs", "ComputeShader", (None, "CREATECOMPUTESHADER_INVALIDSHADERTYPE")


class SamplerState:
    """ID3D11SamplerState: the desc and the runtime Sampler shaders receive."""

    def __init__(self, desc: SamplerDesc):
        self.desc = desc
        self.sampler = Sampler(desc)

    def __repr__(self) -> str:
        return f"<SamplerState {self.desc.filter.name}>"


class RasterizerState:
    """ID3D11RasterizerState."""

    def __init__(self, desc: RasterizerDesc):
        self.desc = desc


class DepthStencilState:
    """ID3D11DepthStencilState."""

    def __init__(self, desc: DepthStencilDesc):
        self.desc = desc


class BlendState:
    """ID3D11BlendState."""

    def __init__(self, desc: BlendDesc):
        self.desc = desc


def _state_desc(obj: Any, cls: type, wrapper: type) -> Any:
    if obj is None:
        return None
    if isinstance(obj, wrapper):
        return obj.desc
    if isinstance(obj, cls):
        return obj
    if isinstance(obj, dict):
        return cls(**obj)
    raise PipelineError(f"expected a {wrapper.__name__} (or {cls.__name__}), got {type(obj).__name__}")


# --------------------------------------------------------------------------------------------
# the device


class _Messages:
    """The info queue shared by a device and its context."""

    def __init__(self) -> None:
        self.messages: list[str] = []

    def warn(self, text: str) -> None:
        self.messages.append(text)
        warnings.warn(text, PipelineWarning, stacklevel=3)


class Device:
    """ID3D11Device: creates resources, views, shaders, state objects and input layouts."""

    def __init__(self, *, strict: bool = True):
        self.strict = strict
        self._queue = _Messages()

    @property
    def messages(self) -> list[str]:
        """Debug-layer warnings so far (also issued as PipelineWarning)."""
        return self._queue.messages

    # -- resources
    def create_buffer(self, desc: BufferDesc | dict, initial_data: Any = None) -> Buffer:
        return Buffer(desc if isinstance(desc, BufferDesc) else BufferDesc(**desc), initial_data)

    def create_texture1d(self, desc: Texture1DDesc, initial_data: Any = None) -> Texture1D:
        return Texture1D(desc, initial_data)

    def create_texture2d(self, desc: Texture2DDesc | dict, initial_data: Any = None) -> Texture2D:
        return Texture2D(desc if isinstance(desc, Texture2DDesc) else Texture2DDesc(**desc), initial_data)

    def create_texture3d(self, desc: Texture3DDesc, initial_data: Any = None) -> Texture3D:
        return Texture3D(desc, initial_data)

    # -- views
    def create_shader_resource_view(self, resource: Resource,
                                    desc: ShaderResourceViewDesc | None = None) -> ShaderResourceView:
        return ShaderResourceView(resource, desc)

    def create_render_target_view(self, resource: Resource,
                                  desc: RenderTargetViewDesc | None = None) -> RenderTargetView:
        return RenderTargetView(resource, desc)

    def create_depth_stencil_view(self, resource: Resource,
                                  desc: DepthStencilViewDesc | None = None) -> DepthStencilView:
        return DepthStencilView(resource, desc)

    def create_unordered_access_view(self, resource: Resource,
                                     desc: UnorderedAccessViewDesc | None = None) -> UnorderedAccessView:
        return UnorderedAccessView(resource, desc)

    # -- shaders
    def create_vertex_shader(self, shader: Shader | str | os.PathLike, class_linkage: Any = None) -> VertexShader:
        return VertexShader(shader)

    def create_pixel_shader(self, shader: Shader | str | os.PathLike, class_linkage: Any = None) -> PixelShader:
        return PixelShader(shader)

    def create_geometry_shader(self, shader: Shader | str | os.PathLike, class_linkage: Any = None) -> GeometryShader:
        return GeometryShader(shader)

    def create_geometry_shader_with_stream_output(
            self, shader: Shader | str | os.PathLike, so_declaration: Sequence[Any],
            buffer_strides: Sequence[int] | None = None,
            rasterized_stream: int = 0, class_linkage: Any = None) -> GeometryShader:
        """CreateGeometryShaderWithStreamOutput(pShaderBytecode, pSODeclaration, pBufferStrides,
        RasterizedStream): ``so_declaration`` are SODeclarationEntry (or tuples in its field
        order); a vertex shader streams out its own outputs (no GS runs);
        ``rasterized_stream`` SO_NO_RASTERIZED_STREAM turns rasterization off."""
        return GeometryShader.with_stream_output(shader, so_declaration, buffer_strides,
                                                 rasterized_stream)

    def create_compute_shader(self, shader: Shader | str | os.PathLike, class_linkage: Any = None) -> ComputeShader:
        return ComputeShader(shader)

    def create_input_layout(self, elements: Sequence[InputElementDesc | tuple | dict],
                            shader_or_bytecode: Any) -> InputLayout:
        """CreateInputLayout(pInputElementDescs, ..., pShaderBytecodeWithInputSignature): the
        layout is checked against the vertex shader's input signature (a VertexShader, a
        compiled Shader or its reflection)."""
        sig = shader_or_bytecode
        if isinstance(sig, _ShaderObject):
            sig = sig.shader
        if sig is None:
            raise PipelineError("ID3D11Device::CreateInputLayout: pShaderBytecodeWithInputSignature "
                                "is NULL; pass the vertex shader the layout is made for.")
        return InputLayout.create(elements, sig, on_warning=self._queue.warn)

    # -- states
    def create_sampler_state(self, desc: SamplerDesc | None = None) -> SamplerState:
        return SamplerState(_state_desc(desc, SamplerDesc, SamplerState) or SamplerDesc())

    def create_rasterizer_state(self, desc: RasterizerDesc | None = None) -> RasterizerState:
        return RasterizerState(_state_desc(desc, RasterizerDesc, RasterizerState) or RasterizerDesc())

    def create_depth_stencil_state(self, desc: DepthStencilDesc | None = None) -> DepthStencilState:
        return DepthStencilState(_state_desc(desc, DepthStencilDesc, DepthStencilState) or DepthStencilDesc())

    def create_blend_state(self, desc: BlendDesc | None = None) -> BlendState:
        return BlendState(_state_desc(desc, BlendDesc, BlendState) or BlendDesc())

    def __repr__(self) -> str:
        return f"<Device strict={self.strict}>"


def create_device(*, strict: bool = True) -> tuple[Device, DeviceContext]:
    """D3D11CreateDevice: a device and its immediate context."""
    dev = Device(strict=strict)
    return dev, DeviceContext(dev)


# --------------------------------------------------------------------------------------------
# the immediate context


def _slot_items(api: str, args: tuple[Any, ...], n_lists: int) -> list[list[Any]]:
    """``(items...)`` or the C++ ``(num, items...)``; single items become one-element lists."""
    if len(args) == n_lists + 1 and isinstance(args[0], int | np.integer) and not isinstance(args[0], bool):
        num = int(args[0])
        lists = [_as_list(a) for a in args[1:]]
        for lst in lists:
            if len(lst) < num:
                raise PipelineError(f"ID3D11DeviceContext::{api}: Num ({num}) is larger than the "
                                    f"array given ({len(lst)} entries)")
        return [lst[:num] for lst in lists]
    if len(args) != n_lists:
        raise PipelineError(f"ID3D11DeviceContext::{api}: expected {n_lists} list argument(s) "
                            f"(optionally preceded by the count), got {len(args)} arguments")
    return [_as_list(a) for a in args]


def _as_list(a: Any) -> list[Any]:
    if a is None:
        return [None]
    if isinstance(a, list | tuple):
        return list(a)
    if isinstance(a, np.ndarray):
        return list(a.reshape(-1))
    return [a]


def _set_slots(api: str, table: list[Any], start: int, items: list[Any]) -> None:
    if isinstance(start, bool) or not isinstance(start, int | np.integer) or start < 0 \
            or start + len(items) > len(table):
        raise PipelineError(f"ID3D11DeviceContext::{api}: StartSlot ({start}) + NumViews "
                            f"({len(items)}) must be at most {len(table)}.")
    for k, it in enumerate(items):
        table[int(start) + k] = it


def _viewport(v: Any) -> Viewport:
    if isinstance(v, Viewport):
        return v
    try:
        if isinstance(v, dict):
            return Viewport(**v)
        return Viewport(*v)
    except (TypeError, ValueError) as e:
        raise PipelineError(f"ID3D11DeviceContext::RSSetViewports: invalid viewport {v!r}: {e}") from None


class DeviceContext:
    """ID3D11DeviceContext (the immediate context): pipeline state, draws, maps, clears."""

    def __init__(self, device: Device):
        self.device = device
        self.state = _draw.PipelineState()
        self.last_draw: _draw.DrawStats | None = None
        #: Skip pixel-shader work whose results cannot reach the targets (see draw._Visibility);
        #: False shades every covered pixel, with identical results (pixel history wants that).
        self.hidden_surface_removal = True
        self._depth_cache: dict[Any, tuple[Any, DepthStencilTarget]] = {}

    @property
    def messages(self) -> list[str]:
        return self.device.messages

    def _warn(self, text: str) -> None:
        self.device._queue.warn(text)

    def clear_state(self) -> None:
        """ClearState: every binding to NULL, every state to its default."""
        self.state = _draw.PipelineState()

    # -- input assembler
    def ia_set_input_layout(self, layout: InputLayout | None) -> None:
        if layout is not None and not isinstance(layout, InputLayout):
            raise PipelineError("ID3D11DeviceContext::IASetInputLayout: expected an InputLayout "
                                "from Device.create_input_layout")
        self.state.input_layout = layout

    def ia_set_vertex_buffers(self, start_slot: int, *args: Any) -> None:
        """IASetVertexBuffers(StartSlot, [NumBuffers,] ppVertexBuffers, pStrides, pOffsets)."""
        api = "IASetVertexBuffers"
        bufs, strides, offsets = _slot_items(api, args, 3)
        if not len(bufs) == len(strides) == len(offsets):
            raise PipelineError(f"ID3D11DeviceContext::{api}: ppVertexBuffers, pStrides and "
                                "pOffsets must have the same length")
        items: list[Any] = []
        for k, (b, s, o) in enumerate(zip(bufs, strides, offsets, strict=True)):
            if b is None:
                items.append(None)
                continue
            if not isinstance(b, Buffer) or not b.bind_flags & BindFlag.VERTEX_BUFFER:
                raise PipelineError(f"ID3D11DeviceContext::{api}: A Buffer trying to be bound to "
                                    f"slot {start_slot + k} did not have the appropriate bind flag "
                                    "set at creation time to allow the Buffer to be bound as a "
                                    "VertexBuffer (D3D11_BIND_VERTEX_BUFFER).")
            if any(t is b for t in self.state.so_targets):
                self._warn(f"ID3D11DeviceContext::{api}: Resource being set to IA VertexBuffer "
                           f"slot {start_slot + k} is still bound on output! Forcing to NULL. "
                           "[ STATE_SETTING WARNING: DEVICE_IASETVERTEXBUFFERS_HAZARD ]")
                items.append(None)
                continue
            items.append(VertexBufferBinding(b, int(s), int(o)))
        _set_slots(api, self.state.vertex_buffers, start_slot, items)

    def ia_set_index_buffer(self, buffer: Buffer | None, format: Format | str | int = Format.R32_UINT,
                            offset: int = 0) -> None:
        api = "IASetIndexBuffer"
        if buffer is None:
            self.state.index_buffer = None
            return
        if not isinstance(buffer, Buffer) or not buffer.bind_flags & BindFlag.INDEX_BUFFER:
            raise PipelineError(f"ID3D11DeviceContext::{api}: A Buffer trying to be bound as an "
                                "IndexBuffer did not have the appropriate bind flag set at "
                                "creation time (D3D11_BIND_INDEX_BUFFER).")
        fmt = Format.parse(format)
        if fmt not in (Format.R16_UINT, Format.R32_UINT):
            raise PipelineError(f"ID3D11DeviceContext::{api}: The Format {fmt.label} is invalid; "
                                "an index buffer must be DXGI_FORMAT_R16_UINT or DXGI_FORMAT_R32_UINT.")
        self.state.index_buffer = (buffer, fmt, int(offset))

    def ia_set_primitive_topology(self, topology: PrimitiveTopology | str | int) -> None:
        self.state.topology = PrimitiveTopology.parse(topology)

    # -- shader stages
    def _set_shader(self, stage: str, cls: type, shader: Any) -> None:
        if shader is not None and not isinstance(shader, cls):
            if isinstance(shader, Shader) and shader.stage == stage:
                shader = cls(shader)
            else:
                raise PipelineError(f"ID3D11DeviceContext::{stage.upper()}SetShader: expected a "
                                    f"{cls.__name__} (from Device.create_{cls.label.lower()[:-6]}_shader)"
                                    f", got {shader!r}")
        setattr(self.state, stage, shader)

    def vs_set_shader(self, shader: VertexShader | None, class_instances: Any = None,
                      num_class_instances: int = 0) -> None:
        self._set_shader("vs", VertexShader, shader)

    def ps_set_shader(self, shader: PixelShader | None, class_instances: Any = None,
                      num_class_instances: int = 0) -> None:
        self._set_shader("ps", PixelShader, shader)

    def gs_set_shader(self, shader: GeometryShader | None, class_instances: Any = None,
                      num_class_instances: int = 0) -> None:
        self._set_shader("gs", GeometryShader, shader)

    def cs_set_shader(self, shader: ComputeShader | None, class_instances: Any = None,
                      num_class_instances: int = 0) -> None:
        self._set_shader("cs", ComputeShader, shader)

    def _set_cbs(self, stage: str, start: int, args: tuple[Any, ...]) -> None:
        api = f"{stage.upper()}SetConstantBuffers"
        (bufs,) = _slot_items(api, args, 1)
        for k, b in enumerate(bufs):
            if b is not None and (not isinstance(b, Buffer) or not b.bind_flags & BindFlag.CONSTANT_BUFFER):
                raise PipelineError(f"ID3D11DeviceContext::{api}: The Buffer at slot {start + k} was "
                                    "not created with D3D11_BIND_CONSTANT_BUFFER, so it cannot be "
                                    "bound as a Constant Buffer.")
        _set_slots(api, self.state.stages[stage].constant_buffers, start, bufs)

    def vs_set_constant_buffers(self, start_slot: int, *buffers: Any) -> None:
        self._set_cbs("vs", start_slot, buffers)

    def ps_set_constant_buffers(self, start_slot: int, *buffers: Any) -> None:
        self._set_cbs("ps", start_slot, buffers)

    def gs_set_constant_buffers(self, start_slot: int, *buffers: Any) -> None:
        self._set_cbs("gs", start_slot, buffers)

    def cs_set_constant_buffers(self, start_slot: int, *buffers: Any) -> None:
        self._set_cbs("cs", start_slot, buffers)

    def _set_srvs(self, stage: str, start: int, args: tuple[Any, ...]) -> None:
        api = f"{stage.upper()}SetShaderResources"
        (views,) = _slot_items(api, args, 1)
        out = []
        for k, v in enumerate(views):
            if v is not None and not isinstance(v, ShaderResourceView):
                raise PipelineError(f"ID3D11DeviceContext::{api}: slot {start + k}: expected a "
                                    f"ShaderResourceView, got {type(v).__name__}")
            if v is not None and self._bound_as_output(v):
                self._warn(f"ID3D11DeviceContext::{api}: Resource being set to {stage.upper()} "
                           f"shader resource slot {start + k} is still bound on output! Forcing to "
                           f"NULL. [ STATE_SETTING WARNING: DEVICE_{stage.upper()}SETSHADERRESOURCES_HAZARD ]")
                v = None
            out.append(v)
        _set_slots(api, self.state.stages[stage].shader_resources, start, out)

    def vs_set_shader_resources(self, start_slot: int, *views: Any) -> None:
        self._set_srvs("vs", start_slot, views)

    def ps_set_shader_resources(self, start_slot: int, *views: Any) -> None:
        self._set_srvs("ps", start_slot, views)

    def gs_set_shader_resources(self, start_slot: int, *views: Any) -> None:
        self._set_srvs("gs", start_slot, views)

    def cs_set_shader_resources(self, start_slot: int, *views: Any) -> None:
        self._set_srvs("cs", start_slot, views)

    def _set_samplers(self, stage: str, start: int, args: tuple[Any, ...]) -> None:
        api = f"{stage.upper()}SetSamplers"
        (samplers,) = _slot_items(api, args, 1)
        out = []
        for k, s in enumerate(samplers):
            if isinstance(s, SamplerDesc):
                s = SamplerState(s)
            if s is not None and not isinstance(s, SamplerState):
                raise PipelineError(f"ID3D11DeviceContext::{api}: slot {start + k}: expected a "
                                    f"SamplerState, got {type(s).__name__}")
            out.append(s)
        _set_slots(api, self.state.stages[stage].samplers, start, out)

    def vs_set_samplers(self, start_slot: int, *samplers: Any) -> None:
        self._set_samplers("vs", start_slot, samplers)

    def ps_set_samplers(self, start_slot: int, *samplers: Any) -> None:
        self._set_samplers("ps", start_slot, samplers)

    def gs_set_samplers(self, start_slot: int, *samplers: Any) -> None:
        self._set_samplers("gs", start_slot, samplers)

    def cs_set_samplers(self, start_slot: int, *samplers: Any) -> None:
        self._set_samplers("cs", start_slot, samplers)

    def cs_set_unordered_access_views(self, start_slot: int, *args: Any) -> None:
        """CSSetUnorderedAccessViews(StartSlot, [NumUAVs,] ppUnorderedAccessViews,
        pUAVInitialCounts): ``initial_counts`` (optional) set the hidden counters of APPEND /
        COUNTER views; -1 (0xFFFFFFFF) keeps a counter's current value."""
        api = "CSSetUnorderedAccessViews"
        if len(args) in (1, 2) and not isinstance(args[0], int | np.integer):
            uavs, counts = _as_list(args[0]), (args[1] if len(args) == 2 else None)
        elif len(args) in (2, 3) and isinstance(args[0], int | np.integer):
            uavs = _as_list(args[1])[: int(args[0])]
            counts = args[2] if len(args) == 3 else None
        else:
            raise PipelineError(f"ID3D11DeviceContext::{api}: expected (StartSlot, [NumUAVs,] "
                                "ppUnorderedAccessViews[, pUAVInitialCounts])")
        self._check_uavs(api, uavs)
        table = self.state.stages["cs"].unordered_access_views
        _set_slots(api, table, start_slot, uavs)
        self._initial_counts(api, uavs, counts)
        self._unbind_inputs(api, uavs, "CS UnorderedAccessView")

    # -- stream output
    def so_set_targets(self, *args: Any) -> None:
        """SOSetTargets([NumBuffers,] ppSOTargets, pOffsets): buffers created with
        D3D11_BIND_STREAM_OUTPUT for slots 0..3 (the others are unbound); an offset of -1
        appends where the buffer's last stream output stopped, any other offset starts
        writing there (14.4).  A buffer bound here is unbound from the IA and from every
        shader-resource slot (the runtime's hazard rule)."""
        api = "SOSetTargets"
        if len(args) == 1:
            bufs, offsets = _as_list(args[0]), None
        else:
            bufs, offsets = _slot_items(api, args, 2)
        if len(bufs) > SO_BUFFER_SLOT_COUNT:
            raise PipelineError(f"ID3D11DeviceContext::{api}: NumBuffers ({len(bufs)}) must be at "
                                f"most {SO_BUFFER_SLOT_COUNT} (D3D11_SO_BUFFER_SLOT_COUNT).")
        offs = [0] * len(bufs) if offsets is None else list(offsets)
        if len(offs) != len(bufs):
            raise PipelineError(f"ID3D11DeviceContext::{api}: ppSOTargets and pOffsets must have "
                                "the same length")
        for k, (b, o) in enumerate(zip(bufs, offs, strict=True)):
            if b is None:
                continue
            if not isinstance(b, Buffer) or not b.bind_flags & BindFlag.STREAM_OUTPUT:
                raise PipelineError(f"ID3D11DeviceContext::{api}: The Buffer at slot {k} was not "
                                    "created with D3D11_BIND_STREAM_OUTPUT, so it cannot be bound "
                                    "as a stream-output target.")
            o = int(o)
            if o not in (-1, 0xFFFFFFFF):
                if not 0 <= o <= b.byte_width:
                    raise PipelineError(f"ID3D11DeviceContext::{api}: pOffsets[{k}] ({o}) is past "
                                        f"the end of the {b.byte_width}-byte Buffer.")
                b.so_filled_size = o
        self.state.so_targets = list(bufs) + [None] * (SO_BUFFER_SLOT_COUNT - len(bufs))
        outputs = {id(b) for b in bufs if b is not None}
        for slot, vb in enumerate(self.state.vertex_buffers):
            if vb is not None and id(vb.buffer) in outputs:
                self._warn(f"ID3D11DeviceContext::{api}: Resource being set to SO buffer is still "
                           f"bound on input (IA vertex buffer slot {slot})! Forcing the input to "
                           "NULL. [ STATE_SETTING WARNING: DEVICE_SOSETTARGETS_HAZARD ]")
                self.state.vertex_buffers[slot] = None
        self._unbind_srvs(api, "SO buffer", lambda srv: id(srv.resource) in outputs)

    def so_get_targets(self) -> list[Buffer | None]:
        """SOGetTargets: the four stream-output slots."""
        return list(self.state.so_targets)

    # -- rasterizer
    def rs_set_state(self, state: RasterizerState | RasterizerDesc | None) -> None:
        self.state.rasterizer = _state_desc(state, RasterizerDesc, RasterizerState)

    def rs_set_viewports(self, *args: Any) -> None:
        """RSSetViewports([NumViewports,] pViewports): Viewport objects or (TopLeftX, TopLeftY,
        Width, Height, MinDepth, MaxDepth) tuples; up to 16, selected per primitive by a
        geometry shader's SV_ViewportArrayIndex (15.8.1)."""
        (vps,) = _slot_items("RSSetViewports", args, 1)
        if len(vps) > _draw.VIEWPORT_SLOTS:
            raise PipelineError(f"ID3D11DeviceContext::RSSetViewports: NumViewports ({len(vps)}) "
                                f"must be at most {_draw.VIEWPORT_SLOTS} "
                                "(D3D11_VIEWPORT_AND_SCISSORRECT_OBJECT_COUNT_PER_PIPELINE).")
        self.state.viewports = [_viewport(v) for v in vps if v is not None]

    def rs_set_scissor_rects(self, *args: Any) -> None:
        """RSSetScissorRects([NumRects,] pRects): D3D11_RECT (left, top, right, bottom)."""
        (rects,) = _slot_items("RSSetScissorRects", args, 1)
        out = []
        for r in rects:
            if r is None:
                continue
            if isinstance(r, dict):
                r = (r["left"], r["top"], r["right"], r["bottom"])
            out.append(tuple(int(v) for v in r))
        self.state.scissor_rects = out

    # -- output merger
    def om_set_render_targets(self, *args: Any) -> None:
        """OMSetRenderTargets([NumViews,] ppRenderTargetViews, pDepthStencilView).  UAVs bound
        with OMSetRenderTargetsAndUnorderedAccessViews stay, except in the slots the RTVs now
        take (they share one numbering, 16.10)."""
        api = "OMSetRenderTargets"
        if len(args) in (2, 3) and isinstance(args[0], int | np.integer) and not isinstance(args[0], bool):
            num, rtvs, dsv = int(args[0]), _as_list(args[1]), (args[2] if len(args) == 3 else None)
            rtvs = rtvs[:num] if num else []
        elif len(args) in (1, 2):
            rtvs, dsv = _as_list(args[0]), (args[1] if len(args) == 2 else None)
        else:
            raise PipelineError(f"ID3D11DeviceContext::{api}: expected (rtvs, dsv) or "
                                "(num, rtvs, dsv)")
        rtvs = list(rtvs)
        self._set_targets(api, rtvs, dsv)
        om = self.state.om_uavs
        for k in range(min(len(rtvs), len(om))):
            om[k] = None

    def om_set_render_targets_and_unordered_access_views(self, *args: Any) -> None:
        """OMSetRenderTargetsAndUnorderedAccessViews(NumRTVs, ppRenderTargetViews,
        pDepthStencilView, UAVStartSlot, NumUAVs, ppUnorderedAccessViews, pUAVInitialCounts),
        or without the two counts: (rtvs, dsv, uav_start_slot, uavs, initial_counts).

        The UAVs take slots ``UAVStartSlot ..`` of the pixel shader's u registers, which continue
        the render targets' numbering (16.10), so UAVStartSlot must be at least NumRTVs; every
        other UAV slot is unbound.  ``initial_counts`` set the hidden counters of APPEND / COUNTER
        views (-1 keeps the current value).  NumRTVs = KEEP_RENDER_TARGETS_AND_DEPTH_STENCIL keeps
        the targets, NumUAVs = KEEP_UNORDERED_ACCESS_VIEWS the UAVs."""
        api = "OMSetRenderTargetsAndUnorderedAccessViews"
        if len(args) in (6, 7) and isinstance(args[0], int | np.integer):
            num_rtvs, rtvs, dsv, start, num_uavs, uavs = args[:6]
            counts = args[6] if len(args) == 7 else None
        elif len(args) in (4, 5):
            rtvs, dsv, start, uavs = args[:4]
            counts = args[4] if len(args) == 5 else None
            keep = KEEP_RENDER_TARGETS_AND_DEPTH_STENCIL
            num_rtvs = (None if isinstance(rtvs, int) and rtvs == keep
                        else 0 if rtvs is None else len(_as_list(rtvs)))
            num_uavs = (None if isinstance(uavs, int) and uavs == KEEP_UNORDERED_ACCESS_VIEWS
                        else 0 if uavs is None else len(_as_list(uavs)))
        else:
            raise PipelineError(f"ID3D11DeviceContext::{api}: expected (NumRTVs, ppRenderTargetViews, "
                                "pDepthStencilView, UAVStartSlot, NumUAVs, ppUnorderedAccessViews"
                                "[, pUAVInitialCounts]) or (rtvs, dsv, uav_start_slot, uavs"
                                "[, initial_counts])")
        keep_rt = num_rtvs is None or int(num_rtvs) == KEEP_RENDER_TARGETS_AND_DEPTH_STENCIL
        keep_uav = num_uavs is None or int(num_uavs) == KEEP_UNORDERED_ACCESS_VIEWS
        if keep_rt:
            n_rt = max((k + 1 for k, r in enumerate(self.state.render_targets) if r is not None),
                       default=0)
        else:
            rt_list = _as_list(rtvs)[: int(num_rtvs)] if int(num_rtvs) else []
            n_rt = len(rt_list)
        if not keep_uav:
            uav_list = _as_list(uavs)[: int(num_uavs)] if int(num_uavs) else []
            start = int(start)
            if uav_list and (start < n_rt or start + len(uav_list) > _draw.UAV_SLOTS):
                raise PipelineError(
                    f"ID3D11DeviceContext::{api}: UAVStartSlot ({start}) and NumUAVs "
                    f"({len(uav_list)}) select slots {start}..{start + len(uav_list) - 1}, but the "
                    f"UAV slots continue the render targets' numbering: they must lie in "
                    f"[NumRTVs ({n_rt}), {_draw.UAV_SLOTS - 1}] (D3D11_PS_CS_UAV_REGISTER_COUNT). "
                    "[ STATE_SETTING ERROR: OMSETRENDERTARGETSANDUNORDEREDACCESSVIEWS_INVALIDUAVSTARTSLOT ]")
            self._check_uavs(api, uav_list)
            views = [v for v in uav_list if v is not None]
            if not keep_rt:
                self._check_uav_targets(api, rt_list, dsv, views)
        if not keep_rt:
            self._set_targets(api, rt_list, dsv)
        if not keep_uav:
            om = self.state.om_uavs
            om[:] = [None] * len(om)
            for k, v in enumerate(uav_list):
                om[start + k] = v
            self._initial_counts(api, uav_list, counts)
            self._unbind_inputs(api, uav_list, "OM UnorderedAccessView")

    def _check_uavs(self, api: str, uavs: Sequence[Any]) -> None:
        for k, u in enumerate(uavs):
            if u is not None and not isinstance(u, UnorderedAccessView):
                raise PipelineError(f"ID3D11DeviceContext::{api}: entry {k}: expected an "
                                    f"UnorderedAccessView, got {type(u).__name__}")

    def _check_uav_targets(self, api: str, rtvs: Sequence[Any], dsv: Any, uavs: Sequence[Any]) -> None:
        outs = {id(r.resource) for r in rtvs if r is not None}
        if dsv is not None:
            outs.add(id(dsv.resource))
        for u in uavs:
            if id(u.resource) in outs:
                raise PipelineError(f"ID3D11DeviceContext::{api}: a resource cannot be bound as a "
                                    "render target or depth-stencil and as an UnorderedAccessView "
                                    "at the same time.")

    def _initial_counts(self, api: str, uavs: Sequence[Any], counts: Any) -> None:
        """pUAVInitialCounts: per UAV, the hidden counter's new value; -1 keeps it."""
        if counts is None:
            return
        cs = _as_list(counts)
        if len(cs) < len(uavs):
            raise PipelineError(f"ID3D11DeviceContext::{api}: pUAVInitialCounts has {len(cs)} "
                                f"entries for {len(uavs)} UAVs")
        for u, c in zip(uavs, cs, strict=False):
            if u is None or c is None:
                continue
            c = int(c)
            if c in (-1, 0xFFFFFFFF) or not u.has_counter:
                continue                    # D3D11 ignores counts of views without a counter
            u.counter = c & 0xFFFFFFFF

    def _unbind_inputs(self, api: str, views: Sequence[Any], what: str) -> None:
        """A resource bound for writing is unbound from every shader-resource slot."""
        outputs = {id(v.resource) for v in views if v is not None}
        self._unbind_srvs(api, what, lambda srv: id(srv.resource) in outputs)

    def _unbind_srvs(self, api: str, what: str, hazard: Any) -> None:
        """The runtime's read/write hazard rule: an SRV that ``hazard`` says overlaps a view
        now bound for writing is forced to NULL, with the debug layer's warning."""
        for stage, st in self.state.stages.items():
            for slot, srv in enumerate(st.shader_resources):
                if srv is not None and hazard(srv):
                    self._warn(f"ID3D11DeviceContext::{api}: Resource being set to {what} is still "
                               f"bound on input ({stage.upper()} slot {slot})! Forcing the input "
                               "to NULL. [ STATE_SETTING WARNING: DEVICE_OMSETRENDERTARGETS_HAZARD ]")
                    st.shader_resources[slot] = None

    def _set_targets(self, api: str, rtvs: list[Any], dsv: Any) -> None:
        if len(rtvs) > _draw.RENDER_TARGET_SLOTS:
            raise PipelineError(f"ID3D11DeviceContext::{api}: at most "
                                f"{_draw.RENDER_TARGET_SLOTS} render targets can be bound")
        for k, r in enumerate(rtvs):
            if r is not None and not isinstance(r, RenderTargetView):
                raise PipelineError(f"ID3D11DeviceContext::{api}: slot {k}: expected a "
                                    f"RenderTargetView, got {type(r).__name__}")
        if dsv is not None and not isinstance(dsv, DepthStencilView):
            raise PipelineError(f"ID3D11DeviceContext::{api}: expected a DepthStencilView, got "
                                f"{type(dsv).__name__}")
        views = [(f"RenderTargetView at slot {k}", r) for k, r in enumerate(rtvs) if r is not None]
        if dsv is not None:
            views.append(("DepthStencilView", dsv))
        if views:
            v0 = views[0][1]
            w0, h0, a0 = v0.width, v0.height, v0.array_size
            for label, v in views[1:]:
                if (v.width, v.height, v.array_size) != (w0, h0, a0):
                    raise PipelineError(
                        f"ID3D11DeviceContext::{api}: The {label} is not compatible with the "
                        f"{views[0][0]}: the effective dimensions of the Views must be equal; "
                        f"{views[0][0]} is (w:{w0},h:{h0},as:{a0}), the {label} is "
                        f"(w:{v.width},h:{v.height},as:{v.array_size}). "
                        "[ STATE_SETTING ERROR #388: OMSETRENDERTARGETS_INVALIDVIEW ]")
        self.state.render_targets = rtvs + [None] * (_draw.RENDER_TARGET_SLOTS - len(rtvs))
        self.state.depth_stencil_view = dsv
        targets = {id(r.resource) for r in rtvs if r is not None}
        self._unbind_srvs(api, "OM RenderTarget", lambda srv: id(srv.resource) in targets)
        if dsv is not None:
            self._unbind_srvs(api, "OM DepthStencil", lambda srv: dsv_hazard(dsv, srv))

    def _bound_as_output(self, srv: ShaderResourceView) -> bool:
        st = self.state
        if st.depth_stencil_view is not None and dsv_hazard(st.depth_stencil_view, srv):
            return True
        resource = srv.resource
        uavs = list(st.om_uavs) + list(st.stages["cs"].unordered_access_views)
        return (any(r is not None and r.resource is resource for r in st.render_targets)
                or any(u is not None and u.resource is resource for u in uavs)
                or any(t is resource for t in st.so_targets))

    def om_set_blend_state(self, state: BlendState | BlendDesc | None,
                           blend_factor: Sequence[float] | None = None,
                           sample_mask: int = 0xFFFFFFFF) -> None:
        """OMSetBlendState(pBlendState, BlendFactor, SampleMask); a NULL factor means
        (1, 1, 1, 1)."""
        self.state.blend = _state_desc(state, BlendDesc, BlendState)
        bf = (1.0, 1.0, 1.0, 1.0) if blend_factor is None else tuple(float(c) for c in blend_factor)
        if len(bf) != 4:
            raise PipelineError("ID3D11DeviceContext::OMSetBlendState: BlendFactor must have 4 components")
        self.state.blend_factor = bf  # type: ignore[assignment]
        self.state.sample_mask = int(sample_mask) & 0xFFFFFFFF

    def om_set_depth_stencil_state(self, state: DepthStencilState | DepthStencilDesc | None,
                                   stencil_ref: int = 0) -> None:
        self.state.depth_stencil = _state_desc(state, DepthStencilDesc, DepthStencilState)
        self.state.stencil_ref = int(stencil_ref)

    # -- clears
    def clear_render_target_view(self, rtv: RenderTargetView, color: Sequence[float]) -> None:
        """ClearRenderTargetView: every texel of the view set to ``color`` (RGBA floats)."""
        if not isinstance(rtv, RenderTargetView):
            raise PipelineError("ID3D11DeviceContext::ClearRenderTargetView: expected a RenderTargetView")
        for s in range(rtv.array_size):
            clear_render_target(ColorTarget(rtv.target(s), rtv.format), color)
        rtv.resource.touch()

    def clear_depth_stencil_view(self, dsv: DepthStencilView, clear_flags: Any = ClearFlag.DEPTH,
                                 depth: float = 1.0, stencil: int = 0) -> None:
        """ClearDepthStencilView(pDepthStencilView, ClearFlags, Depth, Stencil)."""
        if not isinstance(dsv, DepthStencilView):
            raise PipelineError("ID3D11DeviceContext::ClearDepthStencilView: expected a DepthStencilView")
        flags = _flags(ClearFlag, clear_flags, ("D3D11_CLEAR_",), "ClearFlags")
        for flag, plane, ro, num in ((ClearFlag.DEPTH, "DEPTH", DsvFlag.READ_ONLY_DEPTH, 2097369),
                                     (ClearFlag.STENCIL, "STENCIL", DsvFlag.READ_ONLY_STENCIL, 2097370)):
            if flags & flag and dsv.flags & ro:
                raise PipelineError(
                    f"ID3D11DeviceContext::ClearDepthStencilView: D3D11_CLEAR_{plane} is set, but "
                    f"the view was created with D3D11_DSV_READ_ONLY_{plane}: a read-only view "
                    "cannot be cleared (clear through a writable view of the same texture). "
                    f"[ RESOURCE_MANIPULATION ERROR #{num}: CLEARDEPTHSTENCILVIEW_{plane}_READONLY ]")
        if dsv.array_size == 1:                 # the common case: keep the merger's planes
            t = _draw.depth_target(dsv, self._depth_cache)
            clear_depth_stencil(t, flags, depth, stencil)
            _draw.store_depth(dsv, t, self._depth_cache)
            return
        for s in range(dsv.array_size):
            raw = dsv.target(s)
            t = DepthStencilTarget.from_bytes(dsv.format, raw)
            clear_depth_stencil(t, flags, depth, stencil)
            raw[...] = t.to_bytes()
        dsv.resource.touch()

    def clear_unordered_access_view_uint(self, uav: UnorderedAccessView, values: Sequence[int]) -> None:
        """ClearUnorderedAccessViewUint: every element of the view set to ``values`` (4 UINTs)
        bit for bit, with no format conversion: channel i of n bits receives the low n bits of
        values[i]; a raw or structured buffer view receives values[0] in every 32-bit word."""
        api = "ID3D11DeviceContext::ClearUnorderedAccessViewUint"
        vals = self._clear_values(api, uav, values)
        ints = [int(v) & 0xFFFFFFFF for v in vals]
        if uav.structured or uav.raw_view:
            uav.buffer_bytes().view(np.uint32)[:] = ints[0]
        else:
            info = format_info(uav.format)
            word = 0
            for ch in info.channels:
                if ch.component is not None:
                    word |= (ints[ch.component] & ((1 << ch.bits) - 1)) << ch.offset
            pattern = np.frombuffer(word.to_bytes(info.bytes_per_element, "little"), np.uint8)
            self._fill_uav(uav, pattern)
        uav.resource.touch()

    def clear_unordered_access_view_float(self, uav: UnorderedAccessView, values: Sequence[float]) -> None:
        """ClearUnorderedAccessViewFloat: every element set to ``values`` (4 floats) converted to
        the view's format; only FLOAT, UNORM and SNORM views (not integer, raw or structured)."""
        api = "ID3D11DeviceContext::ClearUnorderedAccessViewFloat"
        vals = self._clear_values(api, uav, values)
        if uav.structured or uav.raw_view or format_info(uav.format).shader_type != "float":
            what = "a structured" if uav.structured else "a raw" if uav.raw_view else uav.format.label
            raise PipelineError(f"{api}: The view is {what} view; ClearUnorderedAccessViewFloat "
                                "works on FLOAT, UNORM and SNORM formats only (use "
                                "ClearUnorderedAccessViewUint).")
        pattern = encode(uav.format, np.asarray(vals, np.float32)[None, :])[0]
        self._fill_uav(uav, pattern)
        uav.resource.touch()

    @staticmethod
    def _clear_values(api: str, uav: Any, values: Sequence[Any]) -> list[Any]:
        if not isinstance(uav, UnorderedAccessView):
            raise PipelineError(f"{api}: expected an UnorderedAccessView, got {type(uav).__name__}")
        vals = list(values)
        if len(vals) != 4:
            raise PipelineError(f"{api}: Values must have 4 components, got {len(vals)}")
        return vals

    @staticmethod
    def _fill_uav(uav: UnorderedAccessView, pattern: np.ndarray) -> None:
        if isinstance(uav.resource, Buffer):
            uav.buffer_bytes().reshape(-1, pattern.size)[:] = pattern
        else:
            for sub in uav.texture_slices():
                sub[...] = pattern

    # -- CPU access
    def map(self, resource: Resource, subresource: int = 0, map_type: MapType | str | int = MapType.WRITE_DISCARD,
            map_flags: int = 0) -> MappedSubresource:
        """Map: CPU access to a subresource.  DYNAMIC resources take WRITE_DISCARD (the old
        contents are gone: hlslpy hands out zeroed memory, so a partial write is visible as
        such) or WRITE_NO_OVERWRITE (buffers); STAGING resources READ / WRITE / READ_WRITE as
        their CPUAccessFlags allow."""
        api = "ID3D11DeviceContext::Map"
        mt = MapType.parse(map_type)
        tag = " [ RESOURCE_MANIPULATION ERROR #2097210: RESOURCE_MAP_INVALIDMAPTYPE ]"
        u, cpu = resource.usage, resource.cpu_access_flags
        if mt in (MapType.WRITE_DISCARD, MapType.WRITE_NO_OVERWRITE):
            if u is not Usage.DYNAMIC:
                raise PipelineError(f"{api}: Map cannot be called with MAP_{mt.name} access, because "
                                    "the Resource was not created as D3D11_USAGE_DYNAMIC. "
                                    "D3D11_USAGE_DYNAMIC Resources must use either MAP_WRITE_DISCARD "
                                    f"or MAP_WRITE_NO_OVERWRITE with Map.{tag}")
            if mt is MapType.WRITE_NO_OVERWRITE and not isinstance(resource, Buffer):
                raise PipelineError(f"{api}: MAP_WRITE_NO_OVERWRITE is only valid for Buffers.{tag}")
        else:
            if u is Usage.DYNAMIC:
                raise PipelineError(f"{api}: Map cannot be called with MAP_{mt.name} access, because "
                                    "the Resource was created as D3D11_USAGE_DYNAMIC. "
                                    "D3D11_USAGE_DYNAMIC Resources must use either MAP_WRITE_DISCARD "
                                    f"or MAP_WRITE_NO_OVERWRITE with Map.{tag}")
            if mt in (MapType.READ, MapType.READ_WRITE) and not cpu & CpuAccessFlag.READ:
                raise PipelineError(f"{api}: Map cannot be called with MAP_{mt.name} access, because "
                                    f"the Resource was not created with the D3D11_CPU_ACCESS_READ flag.{tag}")
            if mt in (MapType.WRITE, MapType.READ_WRITE) and not cpu & CpuAccessFlag.WRITE:
                raise PipelineError(f"{api}: Map cannot be called with MAP_{mt.name} access, because "
                                    f"the Resource was not created with the D3D11_CPU_ACCESS_WRITE flag.{tag}")
        try:
            data, row, depth = resource.subresource_bytes(int(subresource))  # type: ignore[attr-defined]
        except PipelineError:
            raise PipelineError(f"{api}: Subresource {subresource} is invalid. [ RESOURCE_MANIPULATION "
                                "ERROR #2097211: RESOURCE_MAP_INVALIDSUBRESOURCE ]") from None
        if int(subresource) in resource.mapped:
            raise PipelineError(f"{api}: Subresource {subresource} is already mapped. "
                                "[ RESOURCE_MANIPULATION ERROR #2097213: RESOURCE_MAP_ALREADYMAPPED ]")
        resource.mapped.add(int(subresource))
        if mt is MapType.WRITE_DISCARD:
            data[...] = 0
        view = data.view()
        if mt is MapType.READ:
            view.flags.writeable = False
        return MappedSubresource(view, row, depth)

    def unmap(self, resource: Resource, subresource: int = 0) -> None:
        if int(subresource) not in resource.mapped:
            raise PipelineError(f"ID3D11DeviceContext::Unmap: Subresource {subresource} is not mapped. "
                                "[ RESOURCE_MANIPULATION ERROR #2097218: RESOURCE_UNMAP_NOTMAPPED ]")
        resource.mapped.discard(int(subresource))
        resource.touch()

    def update_subresource(self, resource: Resource, subresource: int, box: Any, data: Any,
                           row_pitch: int = 0, depth_pitch: int = 0) -> None:
        """UpdateSubresource(pDstResource, DstSubresource, pDstBox, pSrcData, SrcRowPitch,
        SrcDepthPitch)."""
        update_subresource(resource, subresource, box, data, row_pitch, depth_pitch)

    def generate_mips(self, view: ShaderResourceView) -> None:
        generate_mips(view)

    def copy_resource(self, dst: Resource, src: Resource) -> None:
        """CopyResource: same type, dimensions and format family."""
        api = "ID3D11DeviceContext::CopyResource"
        if type(dst) is not type(src):
            raise PipelineError(f"{api}: the resources must be of the same type")
        if dst.usage is Usage.IMMUTABLE:
            raise PipelineError(f"{api}: the destination cannot be D3D11_USAGE_IMMUTABLE")
        if isinstance(src, Buffer):
            if dst.byte_width != src.byte_width:  # type: ignore[attr-defined]
                raise PipelineError(f"{api}: the Buffers must have the same ByteWidth")
            dst.data[...] = src.data  # type: ignore[attr-defined]
        else:
            assert isinstance(src, Texture) and isinstance(dst, Texture)
            same = [a.shape for a in src.subresources] == [a.shape for a in dst.subresources]
            fam = format_info(src.format).typeless_family
            if not same or (src.format is not dst.format and (fam is None or fam is not format_info(dst.format).typeless_family)):
                raise PipelineError(f"{api}: the textures must have the same dimensions, mip "
                                    "levels, array size and format family")
            for a, b in zip(dst.subresources, src.subresources, strict=True):
                a[...] = b
        dst.touch()

    # -- draws
    def _draw(self, call: _draw.DrawCall) -> _draw.DrawStats:
        try:
            stats = _draw.draw(self.state, call, warn=self._warn, strict=self.device.strict,
                               depth_cache=self._depth_cache,
                               hidden_surface_removal=self.hidden_surface_removal)
        except Exception:
            self._depth_cache.clear()
            raise
        self.last_draw = stats
        return stats

    def dispatch(self, thread_group_count_x: int, thread_group_count_y: int = 1,
                 thread_group_count_z: int = 1) -> None:
        """Dispatch(ThreadGroupCountX, ThreadGroupCountY, ThreadGroupCountZ): runs the bound
        compute shader (18) over that many thread groups; results land in the bound UAVs."""
        groups = (_u(thread_group_count_x), _u(thread_group_count_y), _u(thread_group_count_z))
        _draw.dispatch(self.state, groups, warn=self._warn, strict=self.device.strict)

    def draw(self, vertex_count: int, start_vertex_location: int = 0) -> None:
        self._draw(_draw.DrawCall("Draw", _u(vertex_count), False, _u(start_vertex_location)))

    def draw_auto(self) -> None:
        """DrawAuto: draw as many vertices as stream output wrote into the buffer bound at
        IA vertex-buffer slot 0: (BufferFilledSize - offset) / stride (14.5)."""
        api = "DrawAuto"
        vb = self.state.vertex_buffers[0]
        if vb is None or not vb.buffer.bind_flags & BindFlag.STREAM_OUTPUT:
            raise PipelineError(f"ID3D11DeviceContext::{api}: DrawAuto needs a Buffer that was a "
                                "stream-output target (D3D11_BIND_STREAM_OUTPUT) bound at IA "
                                "vertex-buffer slot 0.")
        if vb.stride == 0:
            raise PipelineError(f"ID3D11DeviceContext::{api}: the vertex buffer at slot 0 has "
                                "stride 0, so no vertex count can be derived.")
        count = max(0, vb.buffer.so_filled_size - vb.offset) // vb.stride
        self._draw(_draw.DrawCall(api, count, False, 0))

    def draw_indexed(self, index_count: int, start_index_location: int = 0,
                     base_vertex_location: int = 0) -> None:
        self._draw(_draw.DrawCall("DrawIndexed", _u(index_count), True, _u(start_index_location),
                                  int(base_vertex_location)))

    def draw_instanced(self, vertex_count_per_instance: int, instance_count: int,
                       start_vertex_location: int = 0, start_instance_location: int = 0) -> None:
        self._draw(_draw.DrawCall("DrawInstanced", _u(vertex_count_per_instance), False,
                                  _u(start_vertex_location), 0, _u(instance_count),
                                  _u(start_instance_location)))

    def draw_indexed_instanced(self, index_count_per_instance: int, instance_count: int,
                               start_index_location: int = 0, base_vertex_location: int = 0,
                               start_instance_location: int = 0) -> None:
        self._draw(_draw.DrawCall("DrawIndexedInstanced", _u(index_count_per_instance), True,
                                  _u(start_index_location), int(base_vertex_location),
                                  _u(instance_count), _u(start_instance_location)))


def _u(v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, int | np.integer) or not 0 <= int(v) <= 0xFFFFFFFF:
        raise PipelineError(f"expected a UINT, got {v!r}")
    return int(v)
