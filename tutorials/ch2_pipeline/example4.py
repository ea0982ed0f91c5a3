"""Chapter 2's shared set-up: the rectangle of the author's Example4 (Sect. 2.9).

Lessons 2.9, 2.9b and 2.9c draw the same textured rectangle - the vertex shader of Sect. 2.9 with
its three-element layout, the constant buffer TIME of Sect. 2.8, the states of the 2D examples -
and differ only in their pixel shader and what it reads.  This module is that frame in the
book's order (the C++ calls in snake_case); the lessons load it with ``lesson.helper("example4")``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

import hlslpy
from hlslpy import assets
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData
from hlslpy.pipeline.states import FLT_MAX, DepthStencilDesc, RasterizerDesc, SamplerDesc
from hlslpy.tutorial import create_window, rgba8


@dataclass
class Frame:
    device: Any
    context: Any
    back_buffer: Any
    target: Any
    depth_stencil: Any
    vbuffer: Any
    stride: int
    ibuffer: Any
    layout: Any
    vs: Any
    cbuffer0: Any

    def stone_texture(self) -> None:
        """Sect. 2.9's sampler in s0 and texture in t0 (the author's Brick_D.dds; a stone wall here)."""
        bind_stone_texture(self.device, self.context)

    def draw(self, ps: Any, time: float) -> np.ndarray:
        """Clear; Map/Unmap the time (temp[0].x = time0/60.0f, the frame counter of Example4 at 60
        frames per second); VSSetConstantBuffers(0, 1, &CBuffer0); the strip:
        IASetPrimitiveTopology(TRIANGLESTRIP), DrawIndexed(4, 0, 0); the back buffer."""
        context = self.context
        time0 = time * 60.0
        context.clear_render_target_view(self.target, (0.0, 0.0, 0.0, 1.0))
        context.clear_depth_stencil_view(self.depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
        mapped = context.map(self.cbuffer0, 0, "D3D11_MAP_WRITE_DISCARD", 0)
        mapped.as_array(np.float32)[0] = time0 / 60.0
        context.unmap(self.cbuffer0, 0)
        context.vs_set_constant_buffers(0, 1, [self.cbuffer0])
        context.ia_set_vertex_buffers(0, 1, [self.vbuffer], [self.stride], [0])
        context.ia_set_index_buffer(self.ibuffer, "DXGI_FORMAT_R32_UINT", 0)
        context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLESTRIP")
        context.ia_set_input_layout(self.layout)
        context.vs_set_shader(self.vs)
        context.ps_set_shader(ps)
        context.draw_indexed(4, 0, 0)
        return rgba8(self.back_buffer)


def bind_sampler(device, context) -> None:
    """2.9: the sampler state in s0 - trilinear filtering, WRAP outside [0, 1]."""
    sampler_state = device.create_sampler_state(SamplerDesc(
        filter="D3D11_FILTER_MIN_MAG_MIP_LINEAR", address_u="D3D11_TEXTURE_ADDRESS_WRAP",
        address_v="D3D11_TEXTURE_ADDRESS_WRAP", address_w="D3D11_TEXTURE_ADDRESS_WRAP",
        mip_lod_bias=0.0, max_anisotropy=1, comparison_func="D3D11_COMPARISON_ALWAYS",
        border_color=(0.0, 0.0, 0.0, 0.0), min_lod=0.0, max_lod=FLT_MAX))
    context.ps_set_samplers(0, 1, [sampler_state])


def bind_stone_texture(device, context) -> None:
    """Sect. 2.9's sampler in s0 and texture in t0 (the author's Brick_D.dds; a stone wall here)."""
    bind_sampler(device, context)

    # 2.9: the texture - LoadFromDDSFile + CreateShaderResourceView; here a generated stone
    # wall (Texture.from_image builds the texture with its full mip chain, as a DDS file has it)
    texture = hlslpy.Texture.from_image(assets.stone(256), format="DXGI_FORMAT_R8G8B8A8_UNORM")
    texture_view = device.create_shader_resource_view(texture)
    context.ps_set_shader_resources(0, 1, [texture_view])


def create(lesson, width: int, height: int) -> Frame:
    """Example4's frame up to the pixel shader."""
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM) and its render target view
    device, context, back_buffer, target, depth_stencil = create_window(width, height)

    # 2.9: struct VERTEX { XMFLOAT2 pos; XMFLOAT4 color; XMFLOAT2 tex; }, the author's Example4
    # rectangle: tex (0, 0) at the top-left corner, (1, 1) at the bottom-right one
    rectangle = np.array([
        # pos          color                 tex
        [-0.9, 0.9,    1.0, 0.0, 0.0, 1.0,   0.0, 0.0],    # v0: top-left, red
        [-0.9, -0.9,   0.0, 1.0, 0.0, 1.0,   0.0, 1.0],    # v1: bottom-left, green
        [0.9, 0.9,     0.0, 0.0, 1.0, 1.0,   1.0, 0.0],    # v2: top-right, blue
        [0.9, -0.9,    1.0, 1.0, 0.0, 1.0,   1.0, 1.0],    # v3: bottom-right, yellow
    ], np.float32)
    vbuffer = device.create_buffer(
        BufferDesc(byte_width=rectangle.nbytes, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_VERTEX_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(rectangle))
    indices = np.array([0, 1, 2, 3], np.uint32)
    ibuffer = device.create_buffer(
        BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
        SubresourceData(indices))

    # 2.9: the vertex shader of the first part and its three-element layout
    vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch2_09_vs_tex_full"), profile="vs_5_0"))
    layout = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ], vs)
    # 2.8: the constant buffer TIME
    cbuffer0 = device.create_buffer(
        BufferDesc(byte_width=16, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(np.zeros(4, np.float32)))

    # 2.4: the rasterizer state (no culling) and the depth-stencil state of the 2D examples
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        fill_mode="D3D11_FILL_SOLID", cull_mode="D3D11_CULL_NONE", front_counter_clockwise=False,
        depth_bias=0, depth_bias_clamp=0.0, slope_scaled_depth_bias=0.0, depth_clip_enable=True,
        scissor_enable=False, multisample_enable=False, antialiased_line_enable=False)))
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(depth_enable=False)), 0)

    return Frame(device, context, back_buffer, target, depth_stencil, vbuffer, rectangle.itemsize * 8, ibuffer,
                 layout, vs, cbuffer0)
