"""Chapter 3's shared set-up: the lit sphere of the author's Example9 in square panels.

Sections 3.4 and 3.7 draw the same frame several times - the sphere of Figs. 1.1/1.4 with
Appendix 2's vertex shader, CBUFFER0, Example9's camera and light - once per panel of a figure,
each with its own material in the pixel shader's constant buffer ``$Globals``.  This module is
that frame, in the book's order (the C++ calls in snake_case); the lessons load it with
``lesson.helper("example9")`` and keep in their ``scene.py`` what differs: the pixel shader, its
textures and the materials of the panels.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

import hlslpy
from hlslpy import assets
from hlslpy import xmath as xm
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData, Texture2DDesc
from hlslpy.pipeline.states import FLT_MAX, DepthStencilDesc, RasterizerDesc, SamplerDesc
from hlslpy.tutorial import create_window, rgba8

# 3.1: the constant buffer CBUFFER0 as the C++ fills it - time0, the two matrices, struct LIGHT
# {color, position, direction, parametrs} and the camera position: 14 XMFLOAT4, 224 bytes
CBUFFER0 = np.dtype([("time0", "<f4", 4), ("vpmatrix", "<f4", (4, 4)), ("wmatrix", "<f4", (4, 4)),
                     ("l_color", "<f4", 4), ("l_pos", "<f4", 4), ("l_dir", "<f4", 4),
                     ("l_param", "<f4", 4), ("view_pos", "<f4", 4)])
#: Example9's point light, up, left (world +x) and towards the camera
LIGHT_POS = (1.8, 1.8, 3.0)


@dataclass
class Frame:
    device: Any
    context: Any
    back_buffer: Any
    target: Any
    depth_stencil: Any
    index_count: int
    cbuffer0: Any = None
    constants: Any = None

    def constant_buffer(self, dtype: np.dtype) -> Any:
        """A DYNAMIC constant buffer with CPU write, ByteWidth = the struct's size (3.1)."""
        return self.device.create_buffer(
            BufferDesc(byte_width=dtype.itemsize, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                       cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0))

    def update(self, buffer: Any, data: np.ndarray) -> None:
        """Map(WRITE_DISCARD), memcpy (no XMMatrixTranspose), Unmap."""
        mapped = self.context.map(buffer, 0, "D3D11_MAP_WRITE_DISCARD")
        mapped.write(data)
        self.context.unmap(buffer, 0)

    def white_texture(self) -> Any:
        """App. 3's Texture t0 (the author's wood2.dds) as one white texel, so that only the ambient
        part, which the texture multiplies, is affected and stays as printed."""
        white = np.full((1, 1, 4), 255, np.uint8)
        texture = self.device.create_texture2d(Texture2DDesc(1, 1, 1, 1, "DXGI_FORMAT_R8G8B8A8_UNORM",
                                                             bind_flags="D3D11_BIND_SHADER_RESOURCE"),
                                               SubresourceData(white, 4, 0))
        return self.device.create_shader_resource_view(texture)

    def linear_sampler(self) -> Any:
        """2.9: MIN_MAG_MIP_LINEAR, WRAP, ComparisonFunc ALWAYS, MaxLOD FLOAT32_MAX."""
        return self.device.create_sampler_state(SamplerDesc(
            filter="D3D11_FILTER_MIN_MAG_MIP_LINEAR", address_u="D3D11_TEXTURE_ADDRESS_WRAP",
            address_v="D3D11_TEXTURE_ADDRESS_WRAP", address_w="D3D11_TEXTURE_ADDRESS_WRAP", mip_lod_bias=0.0,
            max_anisotropy=1, comparison_func="D3D11_COMPARISON_ALWAYS", border_color=(0.0, 0.0, 0.0, 0.0),
            min_lod=0.0, max_lod=FLT_MAX))

    def clear(self) -> None:
        self.context.clear_render_target_view(self.target, (0.0, 0.0, 0.0, 1.0))
        self.context.clear_depth_stencil_view(self.depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)

    def draw_panels(self, globals_buffer: Any, panels: list[tuple[Viewport, np.ndarray | None]]) -> np.ndarray:
        """One DrawIndexed(4800, 0, 0) per panel, its material written to ``$Globals`` first (when
        the pixel shader has one); the back buffer as the screen shows it afterwards."""
        for viewport, material in panels:
            if globals_buffer is not None:
                self.update(globals_buffer, material)
            self.context.rs_set_viewports([viewport])
            self.context.draw_indexed(self.index_count, 0, 0)
        return rgba8(self.back_buffer)


def wood_texture(size: int = 256) -> np.ndarray:
    """A stand-in for wood2.dds: brown growth rings running down the texture with a gentle
    waviness and fine grain, seamless in u and v (WRAP), as RGBA8 texels."""
    rng = np.random.default_rng(9)
    v, u = np.meshgrid((np.arange(size) + 0.5) / size, (np.arange(size) + 0.5) / size, indexing="ij")
    wave = np.zeros_like(u)
    for k in range(5):                                   # a few sines of whole periods: it tiles
        fu, fv = rng.integers(0, 3), rng.integers(1, 4)
        wave += np.sin(2 * np.pi * (fu * u + fv * v) + rng.uniform(0, 2 * np.pi)) / (k + 1.5)
    rings = 20 * u + 0.3 * wave
    late = ((rings - np.floor(rings)) ** 2.5)[..., None]  # 0 early wood (light) .. 1 late wood (dark)
    grain = 1 + 0.05 * np.sin(2 * np.pi * (96 * u + 4 * wave))[..., None]
    rgb = np.clip((np.array([0.78, 0.56, 0.34]) * (1 - late) + np.array([0.45, 0.27, 0.13]) * late) * grain, 0, 1)
    return (np.concatenate([rgb, np.ones_like(rgb[..., :1])], axis=-1) * 255 + 0.5).astype(np.uint8)


def panel_grid(width: int, height: int, columns: int, rows: int = 1) -> list[list[Viewport]]:
    """Square viewports, a row of ``columns`` per row, the grid centred in the window: every panel
    is a window of aspect 1, the AspectRatio Example9 passes (1.0f)."""
    size = min(width // columns, height // rows)
    x0, y0 = (width - size * columns) // 2, (height - size * rows) // 2
    return [[Viewport(x0 + i * size, y0 + j * size, size, size, 0.0, 1.0) for i in range(columns)]
            for j in range(rows)]


def create(lesson, width: int, height: int, *, time: float = 0.0,
           light_pos: tuple[float, float, float] = LIGHT_POS, aspect: float = 1.0) -> Frame:
    """Example9's frame up to the pixel shader: buffers, vertex shader, states, CBUFFER0, bound.
    ``aspect`` is the projection's AspectRatio: Example9's 1.0f for square panels, the window's
    width/height for a scene drawn over the whole window."""
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM) and the depth buffer
    device, context, back_buffer, target, depth_stencil = create_window(width, height)

    # 3.1: struct VERTEX { XMFLOAT3 pos; XMFLOAT3 normal; XMFLOAT4 color; XMFLOAT2 tex; } (48 bytes)
    # for the sphere of Figs. 1.1/1.4: 1600 triangles, 861 vertices, the author's CreateSphere
    sphere = assets.sphere(1600)
    vertices = np.hstack([sphere.positions, sphere.normals, sphere.colors, sphere.texcoords]).astype(np.float32)
    vbuffer = device.create_buffer(
        BufferDesc(byte_width=vertices.nbytes, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_VERTEX_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(vertices))
    indices = np.asarray(sphere.indices, np.uint32)
    ibuffer = device.create_buffer(
        BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
        SubresourceData(indices))

    # 3.4: "the vertex shader remains unchanged" - Appendix 2's - with the 4-element layout
    vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("app2_vs_phong"), profile="vs_5_0"))
    layout = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("NORMAL", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ], vs)
    frame = Frame(device, context, back_buffer, target, depth_stencil, len(indices))

    # 3.1: the constant buffer, ByteWidth sizeof(XMFLOAT4)*14, DYNAMIC, CPU write
    cbuffer0 = frame.cbuffer0 = frame.constant_buffer(CBUFFER0)

    # 2.4 / 2.10: no culling, the depth test on
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        fill_mode="D3D11_FILL_SOLID", cull_mode="D3D11_CULL_NONE", front_counter_clockwise=False,
        depth_bias=0, depth_bias_clamp=0.0, slope_scaled_depth_bias=0.0, depth_clip_enable=True,
        scissor_enable=False, multisample_enable=False, antialiased_line_enable=False)))
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(depth_enable=True)), 0)

    # Example9's camera at (0, 0, 3) looking along -z, FovLH(XM_PIDIV4, 1.0f, 0.1f, 100.0f) (square panels)
    pos, at, up = xm.XMFLOAT3(0.0, 0.0, 3.0), xm.XMFLOAT3(0.0, 0.0, -1.0), xm.XMFLOAT3(0.0, 1.0, 0.0)
    view = xm.XMMatrixLookAtLH(xm.XMLoadFloat3(pos), xm.XMVectorAdd(xm.XMLoadFloat3(at), xm.XMLoadFloat3(pos)),
                               xm.XMLoadFloat3(up))
    project = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV4, aspect, 0.1, 100.0)
    constants = frame.constants = np.zeros((), CBUFFER0)
    constants["time0"] = (time * 60.0, 0.0, 0.0, 0.0)
    constants["vpmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixMultiply(view, project))
    constants["wmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixIdentity())
    # 3.1: LIGHT - a white point light
    constants["l_color"] = (1.0, 1.0, 1.0, 1.0)
    constants["l_pos"] = (*light_pos, 1.0)
    constants["l_dir"] = xm.XMVector3Normalize(xm.XMVectorSet(-1.0, 0.0, 0.0, 0.0))
    constants["l_param"] = (1.0, 0.0, 0.0, 0.0)
    constants["view_pos"] = (*pos, 1.0)
    frame.update(cbuffer0, constants)

    # the frame's input assembler and vertex shader, as every panel draws them
    context.ia_set_vertex_buffers(0, 1, [vbuffer], [vertices.itemsize * 12], [0])
    context.ia_set_index_buffer(ibuffer, "DXGI_FORMAT_R32_UINT", 0)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.ia_set_input_layout(layout)
    context.vs_set_shader(vs)
    context.vs_set_constant_buffers(0, 1, [cbuffer0])
    return frame
