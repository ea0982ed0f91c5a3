"""Chapter 4's SSAO pass (Sect. 4.3, Appendix 6) over a drawn G-buffer, shared by 4.3 and 4.3b.

A full-window quad (``screen_quad.py``: the pass-through vertex shader of 2.9) with the SSAO pixel shader reading
the normal target (t1), the depth (t3) and the 64 x 64 random-vector texture of Fig. 4.9 (t7,
``hlslpy.assets.random_vectors``) through a point sampler with WRAP in s1, into one more render
target of the G-buffer's kind, with the depth test off.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import hlslpy
from hlslpy import assets, tutorial
from hlslpy import xmath as xm
from hlslpy.pipeline.resources import Texture
from hlslpy.pipeline.states import FLT_MAX, DepthStencilDesc, RasterizerDesc, SamplerDesc
from hlslpy.tutorial import rgba8

# App. 6: cbuffer Null in b0 - resolution (zw = the screen size), plans (x near, y far) and, in
# the corrected copy, inv_veiw_proj; the lessons' variant also reads the ssao parameters from it
NULL = np.dtype([("resolution", "<f4", 4), ("plans", "<f4", 4), ("inv_veiw_proj", "<f4", (4, 4)),
                 ("ssao_params", "<f4", 4)])
#: Appendix 6's constant ssao = (radius, cone threshold, distance scale, intensity)
APPENDIX_6 = (0.05, 0.05, 5.0, 1.0)


def book_shader(lesson) -> Any:
    """The corrected Appendix 6 as printed, with its constant parameters."""
    return hlslpy.compile(lesson.fixed_listing("app6_ps_ssao.fixed.hlsl"), profile="ps_5_0")


def parameter_shader() -> Any:
    """Lesson 4.3's variant: the four parameters from ``Null.ssao_params`` (the book's per-material
    ``mat.ssao``)."""
    return tutorial.lesson("4.3").compile_variant("app6_ps_ssao.lesson.hlsl", profile="ps_5_0")


def draw(lesson, gb, passes: list[tuple[Any, tuple[float, float, float, float]]]) -> list[np.ndarray]:
    """One draw of the quad per ``(SSAO pixel shader, ssao parameters)``; the AO pictures."""
    device, context = gb.device, gb.context
    # 4.3: the AO target (of the kind of the G-buffer targets)
    ao = gb.target("DXGI_FORMAT_R8G8B8A8_UNORM")

    # 2.9: the pass-through vertex shader and the full-window quad (the chapter's screen_quad.py)
    quad = lesson.helper("screen_quad").create(lesson, device)

    # Fig. 4.9: the 64 x 64 random-vector texture; 4.3: filtering off - a POINT sampler, WRAP so
    # that the noise tiles over the screen - in s1
    random_srv = device.create_shader_resource_view(
        Texture.from_image(assets.random_vectors(64), format="DXGI_FORMAT_R8G8B8A8_UNORM"))
    point_wrap = device.create_sampler_state(SamplerDesc(
        filter="D3D11_FILTER_MIN_MAG_MIP_POINT", address_u="D3D11_TEXTURE_ADDRESS_WRAP",
        address_v="D3D11_TEXTURE_ADDRESS_WRAP", address_w="D3D11_TEXTURE_ADDRESS_WRAP", mip_lod_bias=0.0,
        max_anisotropy=1, comparison_func="D3D11_COMPARISON_ALWAYS", border_color=(0.0, 0.0, 0.0, 0.0),
        min_lod=0.0, max_lod=FLT_MAX))

    # App. 6: cbuffer Null - resolution (zw the screen size), plans (near, far) and inv_veiw_proj
    # = XMMatrixInverse(view * project), copied without transposition
    null = np.zeros((), NULL)
    null["resolution"] = (gb.width, gb.height, gb.width, gb.height)
    null["plans"] = (gb.camera.near, gb.camera.far, 0.0, 0.0)
    null["inv_veiw_proj"] = xm.XMStoreFloat4x4(xm.XMMatrixInverse(None, gb.view_proj))
    null_buffer = gb.constant_buffer(NULL)

    # 4.3: the SSAO pass - the AO target without depth (the depth buffer is read in t3), the
    # normal target in t1, the depth in t3, the noise in t7, the sampler in s1, a full-window quad
    context.om_set_render_targets([ao.rtv], None)
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(depth_enable=False)), 0)
    context.om_set_blend_state(None, None, 0xFFFFFFFF)            # the default: no blending
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(cull_mode="D3D11_CULL_NONE")))
    quad.bind(context)
    context.ps_set_constant_buffers(0, 1, [null_buffer])
    context.ps_set_shader_resources(1, 1, [gb.normal.srv])
    context.ps_set_shader_resources(3, 1, [gb.depth_srv])
    context.ps_set_shader_resources(7, 1, [random_srv])
    context.ps_set_samplers(1, 1, [point_wrap])
    pictures = []
    for shader, params in passes:
        null["ssao_params"] = params
        gb.update(null_buffer, null)
        context.ps_set_shader(device.create_pixel_shader(shader))
        context.clear_render_target_view(ao.rtv, (1.0, 1.0, 1.0, 1.0))
        quad.draw(context)
        pictures.append(rgba8(ao.texture))
    return pictures
