"""Section 2.11: a semi-transparent quad in front of the rotating cube (Example6), Fig. 2.21.

The frame is Example5's cube (the chapter's ``example5.py``: the book's C++ set-up in the book's
order, the C++ method names in snake_case, ``hlslpy.xmath`` for DirectXMath) with the quad's
vertices and indices after the cube's in the same buffers; this file adds the textures, the
blend states and the two draws of Example6.  ``time`` is the moment of the animation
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
from hlslpy.pipeline.states import BlendDesc, RenderTargetBlendDesc
from hlslpy.tutorial import rgba8
from hlslpy.xmath import XMMatrixIdentity


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # 2.10 + 2.11: the cube's 24 vertices and 36 indices, then four more vertices and four more
    # indices for the semi-transparent quad, in the same buffers; CBUFFER0 holds the cube's world
    frame = lesson.helper("example5").create(lesson, width, height, time=time, extra=assets.book_transparent_quad())
    device, context = frame.device, frame.context
    # 2.10: the pixel shader mixing face colour and texture, for both objects; 2.9: the sampler
    ps = device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_10_ps_texture_color_full"),
                                                   profile="ps_5_0"))
    lesson.helper("example4").bind_sampler(device, context)

    # 2.9: the textures (LoadFromDDSFile + CreateShaderResourceView): the cube's, and "one more
    # texture" for the semi-transparent object - its alpha 0.5 never counts, as the pixel
    # shader keeps only the texture's .rgb
    cube_texture = device.create_shader_resource_view(
        hlslpy.Texture.from_image(assets.stone(256), format="DXGI_FORMAT_R8G8B8A8_UNORM"))
    quad_texture = device.create_shader_resource_view(
        hlslpy.Texture.from_image(assets.checker(256, 4, ((1.0, 1.0, 1.0, 0.5), (0.6, 0.6, 0.6, 0.5))),
                                  format="DXGI_FORMAT_R8G8B8A8_UNORM"))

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

    # the frame: clear the target and the depth buffer
    context.clear_render_target_view(frame.target, (0.0, 0.0, 0.0, 1.0))
    context.clear_depth_stencil_view(frame.depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
    context.ia_set_vertex_buffers(0, 1, [frame.vbuffer], [frame.stride], [0])
    context.ia_set_index_buffer(frame.ibuffer, "DXGI_FORMAT_R32_UINT", 0)
    context.ia_set_input_layout(frame.layout)
    context.vs_set_shader(frame.vs)
    context.ps_set_shader(ps)

    # 2.11: blending off, the rotating cube as in the previous example (its world matrix is in
    # CBUFFER0 already)
    context.om_set_blend_state(blendstate_alpha_off, blend_factor, 0xFFFFFFFF)
    context.ps_set_shader_resources(0, 1, [cube_texture])
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.draw_indexed(36, 0, 0)

    # 2.11: then the identity world matrix, the constant buffer updated, the semi-transparent
    # object's texture, blending on, and the quad: a strip of the 4 indices after the cube's 36
    frame.update_world(XMMatrixIdentity())
    context.ps_set_shader_resources(0, 1, [quad_texture])
    context.om_set_blend_state(blendstate_alpha_on, blend_factor, 0xFFFFFFFF)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLESTRIP")
    context.draw_indexed(4, 36, 0)

    # Present: the window shows the colour only - the swap chain ignores the alpha channel, which
    # here holds the quad's 0.6 (SrcBlendAlpha ONE, DestBlendAlpha ZERO); keep the PNG opaque too
    screen = rgba8(frame.back_buffer)
    screen[..., 3] = 255
    return {"transparent": screen}
