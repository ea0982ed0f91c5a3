"""Section 2.7: the outline of a triangle drawn as lines of a given thickness by a geometry
shader (Example11), Fig. 2.12.

Each block below is one piece of the book's C++ set-up, in the book's order, translated to
hlslpy's Device/DeviceContext (the C++ method names in snake_case, same arguments).  The book
gives no thickness or indices; these are the author's Example11: the centred triangle, a
thickness of 0.005 at every vertex, the line strip 0, 1, 2, 0.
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

    # 2.7: struct VERTEX { XMFLOAT2 pos; XMFLOAT4 color; FLOAT size; } - the vertex carries the
    # line thickness (the author's centred triangle of Example2, thickness 0.005)
    triangle = np.array([
        # pos          color                 size
        [0.0, 0.8,     1.0, 0.0, 0.0, 1.0,   0.005],    # v0: red
        [-0.6, -0.8,   0.0, 1.0, 0.0, 1.0,   0.005],    # v1: green
        [0.6, -0.8,    0.0, 0.0, 1.0, 1.0,   0.005],    # v2: blue
    ], np.float32)
    vbuffer = device.create_buffer(
        BufferDesc(byte_width=triangle.nbytes, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_VERTEX_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(triangle))
    indices = np.array([0, 1, 2, 0], np.uint32)                    # the strip returns to v0: a closed outline
    ibuffer = device.create_buffer(
        BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
        SubresourceData(indices))

    # 2.7: the vertex shader passing the thickness on, and the layout with a third element PSIZE
    vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch2_07_vs_thick_line_full"), profile="vs_5_0"))
    layout = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("PSIZE", 0, "DXGI_FORMAT_R32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ], vs)
    # 2.7: the geometry shader (D3DCompileFromFile(..., "main", "gs_5_0", ...), CreateGeometryShader)
    gs = device.create_geometry_shader(hlslpy.compile(lesson.listing("ch2_07_gs_thick_line"), profile="gs_5_0"))
    # 2.6: the pixel shader, unchanged
    ps = device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_06_ps_color"), profile="ps_5_0"))

    # 2.4: the rasterizer state (no culling) and the depth-stencil state of the 2D examples
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        fill_mode="D3D11_FILL_SOLID", cull_mode="D3D11_CULL_NONE", front_counter_clockwise=False,
        depth_bias=0, depth_bias_clamp=0.0, slope_scaled_depth_bias=0.0, depth_clip_enable=True,
        scissor_enable=False, multisample_enable=False, antialiased_line_enable=False)))
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(depth_enable=False)), 0)

    # the frame: clear, bind, the line strip through the geometry shader, DrawIndexed(4, 0, 0)
    context.clear_render_target_view(target, (0.0, 0.0, 0.0, 1.0))
    context.clear_depth_stencil_view(depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
    context.ia_set_vertex_buffers(0, 1, [vbuffer], [triangle.itemsize * 7], [0])
    context.ia_set_index_buffer(ibuffer, "DXGI_FORMAT_R32_UINT", 0)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_LINESTRIP")
    context.ia_set_input_layout(layout)
    context.vs_set_shader(vs)
    context.gs_set_shader(gs)                                      # GSSetShader(geometryShader, NULL, 0)
    context.ps_set_shader(ps)
    context.draw_indexed(4, 0, 0)
    return {"thick_lines": rgba8(back_buffer)}
