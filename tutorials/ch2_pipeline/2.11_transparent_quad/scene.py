"""Section 2.11: a semi-transparent quad in front of the rotating cube (Example6), Fig. 2.21.

Each block below is one piece of the book's C++ set-up, in the book's order, translated to
hlslpy's Device/DeviceContext (the C++ method names in snake_case, same arguments) and to
``hlslpy.xmath`` (DirectXMath under its own names).  ``time`` is the moment of the animation
in seconds: the frame counter ``time0`` is ``time*60``.

The cube is the one of Example5 (``hlslpy.assets.cube``, the printed index order), the quad
the author's (``hlslpy.assets.book_transparent_quad``: vertices 24-27 after the cube's, colour
(0.1, 0.75, 0.75, 0.6), indices 24, 25, 27, 26 after the cube's 36).  The textures are
generated instead of read from DDS files: a stone wall for the cube, a light chequered pane
for the quad (the author's ``win3.dds``).
"""

from __future__ import annotations

import numpy as np

import hlslpy
from hlslpy import assets
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData
from hlslpy.pipeline.states import (
    FLT_MAX,
    BlendDesc,
    DepthStencilDesc,
    RasterizerDesc,
    RenderTargetBlendDesc,
    SamplerDesc,
)
from hlslpy.tutorial import create_window, rgba8
from hlslpy.xmath import (
    XM_PIDIV4,
    XMFLOAT3,
    XMLoadFloat3,
    XMLoadFloat4x4,
    XMMatrixIdentity,
    XMMatrixLookAtLH,
    XMMatrixMultiply,
    XMMatrixPerspectiveFovLH,
    XMMatrixRotationX,
    XMMatrixRotationY,
    XMMatrixRotationZ,
    XMStoreFloat4x4,
)


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM), the depth buffer and their views
    device, context, back_buffer, target, depth_stencil = create_window(width, height)

    # 2.10: projection, view and view_project (the author's camera, as in lesson 2.10)
    project = XMStoreFloat4x4(XMMatrixPerspectiveFovLH(XM_PIDIV4, 1.0, 0.1, 100.0))
    pos, at, up = XMFLOAT3(0.0, 0.0, 3.0), XMFLOAT3(0.0, 0.0, -1.0), XMFLOAT3(0.0, 1.0, 0.0)
    view = XMStoreFloat4x4(XMMatrixLookAtLH(XMLoadFloat3(pos), XMLoadFloat3(at) + XMLoadFloat3(pos),
                                            XMLoadFloat3(up)))
    view_project = XMStoreFloat4x4(XMMatrixMultiply(XMLoadFloat4x4(view), XMLoadFloat4x4(project)))

    # 2.10: the vertex shader and its layout (struct VERTEX { XMFLOAT3 pos; XMFLOAT4 color; XMFLOAT2 tex; })
    vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch2_10_vs_mvp"), profile="vs_5_0"))
    elements = [
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ]
    layout = device.create_input_layout(elements, vs)
    # 2.10: the pixel shader mixing face colour and texture, for both objects
    ps = device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_10_ps_texture_color_full"),
                                                   profile="ps_5_0"))

    # 2.10 + 2.11: the cube's 24 vertices and 36 indices, then four more vertices and four more
    # indices for the semi-transparent quad, in the same buffers
    cube, quad = assets.cube(book_indices=True), assets.book_transparent_quad()
    triangle = cube.interleaved(elements) + quad.interleaved(elements)      # VERTEX Triangle[28]
    indices = np.concatenate([cube.indices, quad.indices + cube.vertex_count]).astype(np.uint32)
    vbuffer = device.create_buffer(
        BufferDesc(byte_width=len(triangle), usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_VERTEX_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(triangle))
    ibuffer = device.create_buffer(
        BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
        SubresourceData(indices))
    stride = len(triangle) // (cube.vertex_count + quad.vertex_count)

    # 2.10: the constant buffer of nine constants (144 bytes): time, view_project, world
    cbuffer0 = device.create_buffer(
        BufferDesc(byte_width=16 * 9, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(np.zeros(4 * 9, np.float32)))

    # 2.9: the sampler state - trilinear filtering, WRAP outside [0, 1]
    sampler_state = device.create_sampler_state(SamplerDesc(
        filter="D3D11_FILTER_MIN_MAG_MIP_LINEAR", address_u="D3D11_TEXTURE_ADDRESS_WRAP",
        address_v="D3D11_TEXTURE_ADDRESS_WRAP", address_w="D3D11_TEXTURE_ADDRESS_WRAP",
        mip_lod_bias=0.0, max_anisotropy=1, comparison_func="D3D11_COMPARISON_ALWAYS",
        border_color=(0.0, 0.0, 0.0, 0.0), min_lod=0.0, max_lod=FLT_MAX))
    context.ps_set_samplers(0, 1, [sampler_state])

    # 2.9: the textures (LoadFromDDSFile + CreateShaderResourceView): the cube's, and "one more
    # texture" for the semi-transparent object - its alpha 0.5 never counts, as the pixel
    # shader keeps only the texture's .rgb
    cube_texture = device.create_shader_resource_view(
        hlslpy.Texture.from_image(assets.stone(256), format="DXGI_FORMAT_R8G8B8A8_UNORM"))
    quad_texture = device.create_shader_resource_view(
        hlslpy.Texture.from_image(assets.checker(256, 4, ((1.0, 1.0, 1.0, 0.5), (0.6, 0.6, 0.6, 0.5))),
                                  format="DXGI_FORMAT_R8G8B8A8_UNORM"))

    # 2.4: the rasterizer state of the book (no culling); 2.10: the depth test on
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        fill_mode="D3D11_FILL_SOLID", cull_mode="D3D11_CULL_NONE", front_counter_clockwise=False,
        depth_bias=0, depth_bias_clamp=0.0, slope_scaled_depth_bias=0.0, depth_clip_enable=True,
        scissor_enable=False, multisample_enable=False, antialiased_line_enable=False)))
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(
        depth_enable=True, depth_write_mask="D3D11_DEPTH_WRITE_MASK_ALL", depth_func="D3D11_COMPARISON_LESS",
        stencil_enable=False)), 0)

    # 2.11: D3D11_BLEND_DESC descb - color = alpha*src + (1 - alpha)*dest; created once with
    # BlendEnable FALSE (BlendstateAlphaOff) and once with BlendEnable TRUE (BlendstateAlphaOn)
    def descb(blend_enable: bool) -> BlendDesc:
        return BlendDesc(alpha_to_coverage_enable=False, independent_blend_enable=False,
                         render_target=RenderTargetBlendDesc(
                             blend_enable=blend_enable, src_blend="D3D11_BLEND_SRC_ALPHA",
                             dest_blend="D3D11_BLEND_INV_SRC_ALPHA", blend_op="D3D11_BLEND_OP_ADD",
                             src_blend_alpha="D3D11_BLEND_ONE", dest_blend_alpha="D3D11_BLEND_ZERO",
                             blend_op_alpha="D3D11_BLEND_OP_ADD", render_target_write_mask=15))
    blendstate_alpha_off = device.create_blend_state(descb(False))
    blendstate_alpha_on = device.create_blend_state(descb(True))
    blend_factor = [0.0, 0.0, 0.0, 0.0]                            # float blendFactor[4]

    def update_cbuffer(world: np.ndarray) -> None:
        # Map/Unmap CBuffer0: time, view_project and world as stored, without transposing
        mapped = context.map(cbuffer0, 0, "D3D11_MAP_WRITE_DISCARD", 0)
        temp = mapped.as_array(np.float32)                         # (XMFLOAT4*)mappedResource.pData
        temp[0] = time0 / 60.0
        temp[4:20] = view_project.ravel()
        temp[20:36] = XMStoreFloat4x4(world).ravel()
        context.unmap(cbuffer0, 0)
        context.vs_set_constant_buffers(0, 1, [cbuffer0])

    # the frame counter of Example6 at this moment of the animation (60 frames per second)
    time0 = time * 60.0

    # the frame: clear the target and the depth buffer
    context.clear_render_target_view(target, (0.0, 0.0, 0.0, 1.0))
    context.clear_depth_stencil_view(depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
    context.ia_set_vertex_buffers(0, 1, [vbuffer], [stride], [0])
    context.ia_set_index_buffer(ibuffer, "DXGI_FORMAT_R32_UINT", 0)
    context.ia_set_input_layout(layout)
    context.vs_set_shader(vs)
    context.ps_set_shader(ps)

    # 2.11: blending off, the rotating cube as in the previous example
    context.om_set_blend_state(blendstate_alpha_off, blend_factor, 0xFFFFFFFF)
    wy = XMMatrixRotationY(time0 / 60.0 * XM_PIDIV4)
    wx = XMMatrixRotationX(time0 / 60.0 * XM_PIDIV4 / 2.0)
    wz = XMMatrixRotationZ(time0 / 60.0 * XM_PIDIV4 / 3.0)
    world = XMMatrixMultiply(wy, wx)
    world = XMMatrixMultiply(world, wz)
    update_cbuffer(world)
    context.ps_set_shader_resources(0, 1, [cube_texture])
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.draw_indexed(36, 0, 0)

    # 2.11: then the identity world matrix, the constant buffer updated, the semi-transparent
    # object's texture, blending on, and the quad: a strip of the 4 indices after the cube's 36
    update_cbuffer(XMMatrixIdentity())
    context.ps_set_shader_resources(0, 1, [quad_texture])
    context.om_set_blend_state(blendstate_alpha_on, blend_factor, 0xFFFFFFFF)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLESTRIP")
    context.draw_indexed(4, 36, 0)

    # Present: the window shows the colour only - the swap chain ignores the alpha channel, which
    # here holds the quad's 0.6 (SrcBlendAlpha ONE, DestBlendAlpha ZERO); keep the PNG opaque too
    screen = rgba8(back_buffer)
    screen[..., 3] = 255
    return {"transparent": screen}
