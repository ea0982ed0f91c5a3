"""Chapter 2's rotating cube of the author's Example5 (Sect. 2.10), shared by 2.10 and 2.10b.

The device with its depth buffer, the camera's view_project, the vertex shader of Sect. 2.10 with
CBUFFER0 (time0, vpmatrix, wmatrix), the cube's 24 vertices and 36 indices, the states, and the
world matrix of the frame at ``time`` - in the book's order (the C++ calls in snake_case).  The
lessons load it with ``lesson.helper("example5")`` and choose the pixel shader.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

import hlslpy
from hlslpy import assets
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData
from hlslpy.pipeline.states import DepthStencilDesc, RasterizerDesc
from hlslpy.tutorial import create_window, rgba8
from hlslpy.xmath import (
    XM_PIDIV4,
    XMFLOAT3,
    XMLoadFloat3,
    XMLoadFloat4x4,
    XMMatrixLookAtLH,
    XMMatrixMultiply,
    XMMatrixPerspectiveFovLH,
    XMMatrixRotationX,
    XMMatrixRotationY,
    XMMatrixRotationZ,
    XMStoreFloat4x4,
)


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
    cbuffer0: Any = None
    view_project: Any = None
    time0: float = 0.0

    def update_world(self, world: Any) -> None:
        """Map/Unmap CBUFFER0: the time, view_project and the world matrix, copied as XMStoreFloat4x4
        stores them, without XMMatrixTranspose (HLSL reads them column_major, i.e. transposed,
        which is why the shader writes mul(M, v)); VSSetConstantBuffers(0, 1, &CBuffer0)."""
        mapped = self.context.map(self.cbuffer0, 0, "D3D11_MAP_WRITE_DISCARD", 0)
        temp = mapped.as_array(np.float32)                         # (XMFLOAT4*)mappedResource.pData
        temp[0] = self.time0 / 60.0                                # temp[0].x: the time
        temp[4:20] = self.view_project.ravel()                     # temp[1..4]: view_project
        temp[20:36] = XMStoreFloat4x4(world).ravel()               # temp[5..8]: world
        self.context.unmap(self.cbuffer0, 0)
        self.context.vs_set_constant_buffers(0, 1, [self.cbuffer0])

    def draw(self, ps: Any) -> np.ndarray:
        """The frame: clear the target and the depth buffer (to 1.0), a triangle list of 36 indices."""
        context = self.context
        context.clear_render_target_view(self.target, (0.0, 0.0, 0.0, 1.0))
        context.clear_depth_stencil_view(self.depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
        context.ia_set_vertex_buffers(0, 1, [self.vbuffer], [self.stride], [0])
        context.ia_set_index_buffer(self.ibuffer, "DXGI_FORMAT_R32_UINT", 0)
        context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
        context.ia_set_input_layout(self.layout)
        context.vs_set_shader(self.vs)
        context.ps_set_shader(ps)
        context.draw_indexed(36, 0, 0)
        return rgba8(self.back_buffer)


def create(lesson, width: int, height: int, *, time: float = 0.0, extra: Any = None) -> Frame:
    """Example5's frame at ``time`` up to the pixel shader, CBUFFER0 filled with the cube's world
    matrix and bound.  ``extra``: a mesh whose vertices and indices follow the cube's in the same
    buffers (2.11's semi-transparent quad; its indices start at 36)."""
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM), the depth buffer and their views
    device, context, back_buffer, target, depth_stencil = create_window(width, height)

    # 2.10: the projection and view matrices and their product view_project (the book gives no
    # numbers; these are the author's: camera at (0, 0, 3) looking along -z, FovLH(pi/4, 1, 0.1, 100))
    project = XMStoreFloat4x4(XMMatrixPerspectiveFovLH(XM_PIDIV4, 1.0, 0.1, 100.0))
    pos, at, up = XMFLOAT3(0.0, 0.0, 3.0), XMFLOAT3(0.0, 0.0, -1.0), XMFLOAT3(0.0, 1.0, 0.0)
    view = XMStoreFloat4x4(XMMatrixLookAtLH(XMLoadFloat3(pos), XMLoadFloat3(at) + XMLoadFloat3(pos),
                                            XMLoadFloat3(up)))
    view_project = XMStoreFloat4x4(XMMatrixMultiply(XMLoadFloat4x4(view), XMLoadFloat4x4(project)))

    # 2.10: the vertex shader with CBUFFER0 (time0, vpmatrix, wmatrix); the layout's POSITION
    # becomes DXGI_FORMAT_R32G32B32_FLOAT: struct VERTEX { XMFLOAT3 pos; XMFLOAT4 color; XMFLOAT2 tex; }
    vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch2_10_vs_mvp"), profile="vs_5_0"))
    elements = [
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ]
    layout = device.create_input_layout(elements, vs)
    # 2.10: the cube - 24 vertices (4 per face, each face its own colour and uv), 36 indices
    cube = assets.cube(book_indices=True)
    triangle = cube.interleaved(elements)                          # VERTEX Triangle[24]
    indices = cube.indices                                         # unsigned long Indices[36]
    vertex_count = cube.vertex_count
    if extra is not None:                                          # 2.11: VERTEX Triangle[28], Indices[40]
        triangle += extra.interleaved(elements)
        indices = np.concatenate([cube.indices, extra.indices + cube.vertex_count]).astype(np.uint32)
        vertex_count += extra.vertex_count
    vbuffer = device.create_buffer(
        BufferDesc(byte_width=len(triangle), usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_VERTEX_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(triangle))
    ibuffer = device.create_buffer(
        BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
        SubresourceData(indices))

    # 2.10: the constant buffer of nine constants (144 bytes): time, view_project, world
    cbuffer0 = device.create_buffer(
        BufferDesc(byte_width=16 * 9, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(np.zeros(4 * 9, np.float32)))

    # 2.4: the rasterizer state of the book (no culling); 2.10: the depth test on
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        fill_mode="D3D11_FILL_SOLID", cull_mode="D3D11_CULL_NONE", front_counter_clockwise=False,
        depth_bias=0, depth_bias_clamp=0.0, slope_scaled_depth_bias=0.0, depth_clip_enable=True,
        scissor_enable=False, multisample_enable=False, antialiased_line_enable=False)))
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(
        depth_enable=True, depth_write_mask="D3D11_DEPTH_WRITE_MASK_ALL", depth_func="D3D11_COMPARISON_LESS",
        stencil_enable=False)), 0)

    # the frame counter of Example5 at this moment of the animation (60 frames per second)
    time0 = time * 60.0

    # 2.10: before filling the constant buffer, the rotation about Y, X and Z at different speeds
    wy = XMMatrixRotationY(time0 / 60.0 * XM_PIDIV4)
    wx = XMMatrixRotationX(time0 / 60.0 * XM_PIDIV4 / 2.0)
    wz = XMMatrixRotationZ(time0 / 60.0 * XM_PIDIV4 / 3.0)
    world = XMMatrixMultiply(wy, wx)
    world = XMMatrixMultiply(world, wz)
    frame = Frame(device, context, back_buffer, target, depth_stencil, vbuffer, len(triangle) // vertex_count,
                  ibuffer, layout, vs, cbuffer0, view_project, time0)
    frame.update_world(world)
    return frame
