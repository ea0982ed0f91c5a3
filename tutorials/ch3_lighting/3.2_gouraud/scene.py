"""Sections 3.1-3.2: Gouraud shading of the sphere, Example7, Fig. 3.2.

Each block below is one piece of the book's C++ set-up, in the book's order, translated to
hlslpy's Device/DeviceContext (the C++ method names in snake_case, same arguments).  Three
pictures: the sphere without lighting (Fig. 3.2, a: the shaders of Sect. 2.10), Gouraud shading
with the directional light (Fig. 3.2, b) and the same with the point-light vertex shader of the
book's instruction (ch3_02_vs_gouraud_point_full).
"""

from __future__ import annotations

import numpy as np

import hlslpy
from hlslpy import assets
from hlslpy import xmath as xm
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData
from hlslpy.pipeline.states import DepthStencilDesc, RasterizerDesc
from hlslpy.tutorial import create_window, rgba8

# 3.1: the constant buffer CBUFFER0 as the C++ fills it - time0, the two matrices, struct LIGHT
# {color, position, direction, parametrs} and the camera position: 14 XMFLOAT4, 224 bytes
CBUFFER0 = np.dtype([("time0", "<f4", 4), ("vpmatrix", "<f4", (4, 4)), ("wmatrix", "<f4", (4, 4)),
                     ("l_color", "<f4", 4), ("l_pos", "<f4", 4), ("l_dir", "<f4", 4),
                     ("l_param", "<f4", 4), ("view_pos", "<f4", 4)])


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM), the depth buffer, the viewport
    device, context, back_buffer, target, depth_stencil = create_window(width, height)
    # the viewport: the window's centred square, because the projection's AspectRatio is 1.0f
    # as the book prints it (a 4:3 viewport would stretch the sphere by 4/3 horizontally)
    size = min(width, height)
    context.rs_set_viewports([Viewport((width - size) // 2, (height - size) // 2, size, size, 0.0, 1.0)])

    # 3.1: struct VERTEX { XMFLOAT3 pos; XMFLOAT3 normal; XMFLOAT4 color; XMFLOAT2 tex; } (48 bytes)
    # for the sphere of Figs. 1.1/1.4: 1600 triangles, 861 vertices, the author's CreateSphere
    # (normal = position, colour (0.5, 0.2, 0.7, 1)) - the book prints no code for it
    sphere = assets.sphere(1600)
    vertices = np.hstack([sphere.positions, sphere.normals, sphere.colors, sphere.texcoords]).astype(np.float32)
    vbuffer = device.create_buffer(
        BufferDesc(byte_width=vertices.nbytes, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_VERTEX_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(vertices))
    indices = np.asarray(sphere.indices, np.uint32)                # unsigned long Indices[4800]
    ibuffer = device.create_buffer(
        BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
        SubresourceData(indices))

    # 3.2: the Gouraud vertex shaders (directional light; the point-light replacement of the R
    # line), the pixel shader, and the 4-element layout with desc[1] = NORMAL
    vs_directional = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch3_02_vs_gouraud"),
                                                                profile="vs_5_0"))
    vs_point = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch3_02_vs_gouraud_point_full"),
                                                          profile="vs_5_0"))
    ps_gouraud = device.create_pixel_shader(hlslpy.compile(lesson.listing("ch3_02_ps_gouraud"), profile="ps_5_0"))
    layout = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("NORMAL", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ], vs_directional)

    # Fig. 3.2, a: the unlit sphere with the shaders of Sect. 2.10; their INPUT has no normal, so
    # this layout reads POSITION, COLOR and TEXCOORD of the same 48-byte vertices and skips NORMAL
    vs_unlit = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch2_10_vs_mvp"), profile="vs_5_0"))
    ps_unlit = device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_10_ps_color"), profile="ps_5_0"))
    layout_unlit = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, 24, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, 40, "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ], vs_unlit)

    # 3.1: the constant buffer, ByteWidth sizeof(XMFLOAT4)*14, DYNAMIC, CPU write
    cbuffer0 = device.create_buffer(
        BufferDesc(byte_width=CBUFFER0.itemsize, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0))

    # 2.4 / 2.10: no culling, the depth test on
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        fill_mode="D3D11_FILL_SOLID", cull_mode="D3D11_CULL_NONE", front_counter_clockwise=False,
        depth_bias=0, depth_bias_clamp=0.0, slope_scaled_depth_bias=0.0, depth_clip_enable=True,
        scissor_enable=False, multisample_enable=False, antialiased_line_enable=False)))
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(depth_enable=True)), 0)

    # 2.10: the camera of the author's examples at (0, 0, 3) looking along -z, up +y;
    # view_project = view * project; FovLH(XM_PIDIV4, 1.0f, 0.1f, 100.0f) as in the book
    pos, at, up = xm.XMFLOAT3(0.0, 0.0, 3.0), xm.XMFLOAT3(0.0, 0.0, -1.0), xm.XMFLOAT3(0.0, 1.0, 0.0)
    view = xm.XMMatrixLookAtLH(xm.XMLoadFloat3(pos), xm.XMVectorAdd(xm.XMLoadFloat3(at), xm.XMLoadFloat3(pos)),
                               xm.XMLoadFloat3(up))
    project = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV4, 1.0, 0.1, 100.0)
    constants = np.zeros((), CBUFFER0)
    constants["time0"] = (time * 60.0, 0.0, 0.0, 0.0)
    constants["vpmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixMultiply(view, project))
    constants["wmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixIdentity())    # the sphere at the origin
    # 3.1: LIGHT - white, at (1.8, 1.8, 3.0), shining along (-1, 0, 0), parametrs (type 1, 0, 0, 0)
    constants["l_color"] = (1.0, 1.0, 1.0, 1.0)
    constants["l_pos"] = (1.8, 1.8, 3.0, 1.0)
    constants["l_dir"] = xm.XMVector3Normalize(xm.XMVectorSet(-1.0, 0.0, 0.0, 0.0))
    constants["l_param"] = (1.0, 0.0, 0.0, 0.0)
    constants["view_pos"] = (*pos, 1.0)
    mapped = context.map(cbuffer0, 0, "D3D11_MAP_WRITE_DISCARD")
    mapped.write(constants)                                        # memcpy, no XMMatrixTranspose
    context.unmap(cbuffer0, 0)

    # the frame, once per vertex shader: clear, bind, DrawIndexed(4800, 0, 0)
    context.ia_set_vertex_buffers(0, 1, [vbuffer], [vertices.itemsize * 12], [0])
    context.ia_set_index_buffer(ibuffer, "DXGI_FORMAT_R32_UINT", 0)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.vs_set_constant_buffers(0, 1, [cbuffer0])
    pictures = {}
    for name, input_layout, vs, ps in (("unlit", layout_unlit, vs_unlit, ps_unlit),
                                       ("directional", layout, vs_directional, ps_gouraud),
                                       ("point", layout, vs_point, ps_gouraud)):
        context.clear_render_target_view(target, (0.0, 0.0, 0.0, 1.0))
        context.clear_depth_stencil_view(depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
        context.ia_set_input_layout(input_layout)
        context.vs_set_shader(vs)
        context.ps_set_shader(ps)
        context.draw_indexed(len(indices), 0, 0)
        pictures[name] = rgba8(back_buffer)
    return pictures
