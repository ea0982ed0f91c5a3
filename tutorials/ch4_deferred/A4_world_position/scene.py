"""Appendix 4: reconstructing a point's world position from its screen position and depth.

Each block below is one piece of the C++ set-up, in the book's order, translated to hlslpy's
Device/DeviceContext (the C++ method names in snake_case, same arguments).  The scene of lesson
4.1 (``hlslpy.assets.scene_objects``) is drawn with the 2.10 vertex shader and the corrected
Appendix 4 pixel shader (``app4_ps_ws_position.fixed.hlsl``): every pixel takes its window x, y
and depth from SV_POSITION, runs them back through ``inv_veiw_proj`` and writes the world
position as its colour.  One picture, ``world_position``: red grows with x, green with y, blue
with z (the R8G8B8A8 target clamps to [0, 1], so negative coordinates are black).
"""

from __future__ import annotations

import numpy as np

import hlslpy
from hlslpy import assets
from hlslpy import xmath as xm
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData
from hlslpy.pipeline.states import DepthStencilDesc, RasterizerDesc
from hlslpy.tutorial import create_window, rgba8

# App. 4: cbuffer Cbuffer : register(b0) { float4 resolution; float4x4 inv_veiw_proj; } - 80 bytes
CBUFFER = np.dtype([("resolution", "<f4", 4), ("inv_veiw_proj", "<f4", (4, 4))])


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM), the depth buffer, the viewport
    device, context, back_buffer, target, depth_stencil = create_window(width, height)

    # 2.10: the MVP vertex shader and its layout, struct VERTEX { XMFLOAT3 pos; XMFLOAT4 color;
    # XMFLOAT2 tex; }; App. 4: the corrected pixel shader
    vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch2_10_vs_mvp"), profile="vs_5_0"))
    elements = [
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ]
    layout = device.create_input_layout(elements, vs)
    ps = device.create_pixel_shader(hlslpy.compile(lesson.fixed_listing("app4_ps_ws_position.fixed.hlsl"),
                                                   profile="ps_5_0"))

    # the objects of the chapter-4 scene, one vertex and one index buffer each
    objects = []
    for obj in assets.scene_objects():
        vertices = obj.mesh.interleaved(elements)
        vbuffer = device.create_buffer(
            BufferDesc(byte_width=len(vertices), usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_VERTEX_BUFFER"),
            SubresourceData(vertices))
        indices = np.asarray(obj.mesh.indices, np.uint32)
        ibuffer = device.create_buffer(
            BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
            SubresourceData(indices))
        objects.append((vbuffer, len(vertices) // obj.mesh.vertex_count, ibuffer, len(indices), obj.world))

    # 2.10: CBUFFER0 of the vertex shader (time0, vpmatrix, wmatrix), DYNAMIC; App. 4: Cbuffer of
    # the pixel shader in b0
    cbuffer0 = device.create_buffer(
        BufferDesc(byte_width=16 * 9, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0))
    cbuffer_ps = device.create_buffer(
        BufferDesc(byte_width=CBUFFER.itemsize, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0))

    # 2.4 / 2.10: no culling, the depth test on
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        fill_mode="D3D11_FILL_SOLID", cull_mode="D3D11_CULL_NONE", front_counter_clockwise=False,
        depth_bias=0, depth_bias_clamp=0.0, slope_scaled_depth_bias=0.0, depth_clip_enable=True,
        scissor_enable=False, multisample_enable=False, antialiased_line_enable=False)))
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(depth_enable=True)), 0)

    # the camera of the chapter-4 scene at (0, 2.5, -6) looking at (0, 0.6, 0)
    view = xm.XMMatrixLookAtLH(xm.XMVectorSet(0.0, 2.5, -6.0, 1.0), xm.XMVectorSet(0.0, 0.6, 0.0, 1.0),
                               xm.XMVectorSet(0.0, 1.0, 0.0, 0.0))
    project = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV4, width / height, 0.1, 100.0)
    view_project = xm.XMMatrixMultiply(view, project)

    # App. 4: resolution and inv_veiw_proj = XMMatrixInverse(nullptr, view * project), stored
    # with XMStoreFloat4x4 and copied without transposition
    constants = np.zeros((), CBUFFER)
    constants["resolution"] = (width, height, 0.0, 0.0)
    constants["inv_veiw_proj"] = xm.XMStoreFloat4x4(xm.XMMatrixInverse(None, view_project))
    mapped = context.map(cbuffer_ps, 0, "D3D11_MAP_WRITE_DISCARD", 0)
    mapped.write(constants)
    context.unmap(cbuffer_ps, 0)

    # the frame: clear, then every object with its world matrix
    context.clear_render_target_view(target, (0.0, 0.0, 0.0, 1.0))
    context.clear_depth_stencil_view(depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.ia_set_input_layout(layout)
    context.vs_set_shader(vs)
    context.vs_set_constant_buffers(0, 1, [cbuffer0])
    context.ps_set_shader(ps)
    context.ps_set_constant_buffers(0, 1, [cbuffer_ps])
    for vbuffer, stride, ibuffer, count, world in objects:
        mapped = context.map(cbuffer0, 0, "D3D11_MAP_WRITE_DISCARD", 0)
        temp = mapped.as_array(np.float32)
        temp[0] = time * 60.0
        temp[4:20] = xm.XMStoreFloat4x4(view_project).ravel()      # no XMMatrixTranspose
        temp[20:36] = xm.XMStoreFloat4x4(world).ravel()
        context.unmap(cbuffer0, 0)
        context.ia_set_vertex_buffers(0, 1, [vbuffer], [stride], [0])
        context.ia_set_index_buffer(ibuffer, "DXGI_FORMAT_R32_UINT", 0)
        context.draw_indexed(count, 0, 0)
    return {"world_position": rgba8(back_buffer)}
