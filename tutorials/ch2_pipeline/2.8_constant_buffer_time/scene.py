"""Section 2.8: the triangle of Example2 with time-animated colours (Example3), Fig. 2.13.

Each block below is one piece of the book's C++ set-up, in the book's order, translated to
hlslpy's Device/DeviceContext (the C++ method names in snake_case, same arguments).  The
``time`` argument is the moment of the animation in seconds: Example3 counts frames in
``time0`` and writes ``time0/60.0f`` into the constant buffer, so the frame shown is number
``time*60`` of a 60-frames-per-second run.
"""

from __future__ import annotations

import numpy as np

import hlslpy
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData
from hlslpy.pipeline.states import DepthStencilDesc, RasterizerDesc
from hlslpy.tutorial import create_window, rgba8


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM) and its render target view
    device, context, back_buffer, target, depth_stencil = create_window(width, height)

    # 2.3: struct VERTEX { XMFLOAT2 pos; XMFLOAT4 color; }, the three vertices of Example2
    triangle = np.array([
        [0.0, 1.0, 1.0, 0.0, 0.0, 1.0],    # v0: red
        [0.5, 0.0, 0.0, 1.0, 0.0, 1.0],    # v1: green
        [1.0, 1.0, 0.0, 0.0, 1.0, 1.0],    # v2: blue
    ], np.float32)
    vbuffer = device.create_buffer(
        BufferDesc(byte_width=triangle.nbytes, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_VERTEX_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(triangle))
    indices = np.array([0, 1, 2], np.uint32)                       # unsigned long Indices[3]
    ibuffer = device.create_buffer(
        BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
        SubresourceData(indices))

    # 2.8: the vertex shader with cbuffer TIME : register(b0), its input layout as in 2.5
    vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch2_08_vs_time_full"), profile="vs_5_0"))
    layout = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ], vs)
    # 2.6: the pixel shader, unchanged
    ps = device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_06_ps_color"), profile="ps_5_0"))

    # 2.8: ID3D11Buffer* CBuffer0, one XMFLOAT4 (16 bytes), initial data XMFLOAT4(0, 0, 0, 0)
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

    # the frame counter of Example3 at this moment of the animation (60 frames per second)
    time0 = time * 60.0

    # the frame: clear; Map(CBuffer0, 0, D3D11_MAP_WRITE_DISCARD, 0, &mappedResource),
    # temp[0].x = time0/60.0f, Unmap, VSSetConstantBuffers(0, 1, &CBuffer0); DrawIndexed(3, 0, 0)
    context.clear_render_target_view(target, (0.0, 0.0, 0.0, 1.0))
    context.clear_depth_stencil_view(depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
    mapped = context.map(cbuffer0, 0, "D3D11_MAP_WRITE_DISCARD", 0)
    temp = mapped.as_array(np.float32)                             # (XMFLOAT4*)mappedResource.pData
    temp[0] = time0 / 60.0
    context.unmap(cbuffer0, 0)
    context.vs_set_constant_buffers(0, 1, [cbuffer0])
    context.ia_set_vertex_buffers(0, 1, [vbuffer], [triangle.itemsize * 6], [0])
    context.ia_set_index_buffer(ibuffer, "DXGI_FORMAT_R32_UINT", 0)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.ia_set_input_layout(layout)
    context.vs_set_shader(vs)
    context.ps_set_shader(ps)
    context.draw_indexed(3, 0, 0)
    return {"triangle": rgba8(back_buffer)}
