"""Chapter 4's deferred lights: the stencil light volumes of Sect. 4.2 over a drawn G-buffer.

For each light its sphere (``assets.light_volume_sphere`` scaled by the radius and moved to the
light, drawn with the vertex shader of 2.10) goes through three passes: (1) back faces, no pixel
shader, stencil INCR on depth fail; (2) front faces, DECR on depth fail; (3) front faces, depth
off, stencil EQUAL 1 and DECR, the lighting shader added with ONE + ONE.  Lessons 4.1 (the lit
scene of Fig. 4.1 f), 4.2, 4.2b and 4.3b (Fig. 4.12 a) use it through ``lesson.helper``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import hlslpy
from hlslpy import assets, tutorial
from hlslpy import xmath as xm
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import (
    BufferDesc,
    ShaderResourceViewDesc,
    SubresourceData,
    Texture2DDesc,
)
from hlslpy.pipeline.states import (
    BlendDesc,
    DepthStencilDesc,
    DepthStencilOpDesc,
    RasterizerDesc,
    RenderTargetBlendDesc,
    SamplerDesc,
)
from hlslpy.tutorial import rgba8

# 4.2: the light's constant buffer (b1) of the point-light shader
POINT_LIGHT = np.dtype([("light_pos", "<f4", 4), ("light_color", "<f4", 4), ("l_param", "<f4", 4),
                        ("view_pos", "<f4", 4)])
LIGHT_COUNT = 32


def point_light_shader() -> Any:
    """Lesson 4.2's point-light pixel shader: Appendix 4 + Sect. 3.5 + Appendix 3's Cook-Torrance."""
    return tutorial.lesson("4.2").compile_variant("app4_ps_ws_position.lesson.hlsl", profile="ps_5_0")


def point_lights(count: int = LIGHT_COUNT, *, spread=((-4.5, 4.5), (0.2, 1.4), (-3.5, 4.5)), seed: int = 7,
                 power: float = 9.0, white: float = 0.0, radii: tuple[float, float] = (1.0, 2.0),
                 ) -> list[tuple[tuple[float, float, float], tuple[float, float, float], float]]:
    """The book gives no scene values: a fixed random set of lights (position, colour, radius)
    in the box ``spread``; hues mixed with ``white`` (0: saturated), radii in ``radii``.  The
    defaults are lesson 4.2's coloured lights just above the floor."""
    rng = np.random.default_rng(seed)
    lights = []
    for _ in range(count):
        pos = tuple(rng.uniform(lo, hi) for lo, hi in spread)
        hue = rng.uniform(0.0, 1.0)
        rgb = np.clip(np.abs(((hue * 6.0 + np.array([0.0, 4.0, 2.0])) % 6.0) - 3.0) - 1.0, 0.0, 1.0)
        lights.append((pos, tuple(power * ((1.0 - white) * rgb + white)), rng.uniform(*radii)))
    return lights


def point_light_buffers(lights, eye) -> list[tuple[tuple[float, float, float], float, np.ndarray]]:
    """Each light as (position, radius, its POINT_LIGHT constants): l_min 0.1, l_max = the radius."""
    out = []
    for pos, color, radius in lights:
        light = np.zeros((), POINT_LIGHT)
        light["light_pos"] = (*pos, 1.0)
        light["light_color"] = (*color, 1.0)
        light["l_param"] = (0.1, radius, 0.0, 0.0)
        light["view_pos"] = (*eye, 1.0)
        out.append((pos, radius, light))
    return out


def draw(lesson, gb, pictures: dict[str, tuple[Any, list]], *, back_buffer_format: str = "DXGI_FORMAT_R8G8B8A8_UNORM_SRGB",
         ) -> dict[str, np.ndarray]:
    """For every picture ``name: (lighting pixel shader, lights)`` the final surface cleared and
    every light ``(position, radius, its constant buffer b1)`` drawn with the three stencil passes.
    The back buffer is sRGB by default: the lights are summed in linear values by the blender and
    encoded once (D3D11.3 3.2.3.7-8, blending of sRGB render targets happens in linear space)."""
    device, context = gb.device, gb.context
    # 4.2: the lighting pass tests against the G-buffer's depth and reads the depth as a texture
    # at the same time: it reads a copy (CopyResource after the G-buffer pass) through an
    # R24_UNORM_X8_TYPELESS view (hlslpy does not yet let a D3D11_DSV_READ_ONLY_DEPTH view share
    # the buffer with a shader-resource view, which D3D11 allows)
    depth_copy = device.create_texture2d(Texture2DDesc(gb.width, gb.height, 1, 1, "DXGI_FORMAT_R24G8_TYPELESS",
                                                       bind_flags="D3D11_BIND_SHADER_RESOURCE"))
    depth_srv = device.create_shader_resource_view(depth_copy, ShaderResourceViewDesc(
        "DXGI_FORMAT_R24_UNORM_X8_TYPELESS", "D3D11_SRV_DIMENSION_TEXTURE2D", most_detailed_mip=0, mip_levels=1))
    context.copy_resource(depth_copy, gb.depth)

    back_buffer = device.create_texture2d(Texture2DDesc(gb.width, gb.height, 1, 1, back_buffer_format,
                                                        bind_flags="D3D11_BIND_RENDER_TARGET"))
    target = device.create_render_target_view(back_buffer)

    # the light volume: the sphere with 2.10's vertex layout (POSITION, COLOR, TEXCOORD) and VS
    sphere = assets.light_volume_sphere(12, 6)
    volume = np.hstack([sphere.positions, np.ones((sphere.vertex_count, 4)),
                        np.zeros((sphere.vertex_count, 2))]).astype(np.float32)
    volume_vb = device.create_buffer(BufferDesc(byte_width=volume.nbytes, bind_flags="D3D11_BIND_VERTEX_BUFFER"),
                                     SubresourceData(volume))
    volume_ib = device.create_buffer(BufferDesc(byte_width=4 * len(sphere.indices),
                                                bind_flags="D3D11_BIND_INDEX_BUFFER"),
                                     SubresourceData(np.asarray(sphere.indices, np.uint32)))
    volume_vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch2_10_vs_mvp"), profile="vs_5_0"))
    volume_layout = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ], volume_vs)

    # 4.2: the states - passes 1-2 without colour, pass 3 ONE + ONE; depth writes off throughout
    no_color = device.create_blend_state(BlendDesc(render_target=RenderTargetBlendDesc(
        blend_enable=False, render_target_write_mask=0)))
    additive = device.create_blend_state(BlendDesc(render_target=RenderTargetBlendDesc(
        True, "D3D11_BLEND_ONE", "D3D11_BLEND_ONE", "D3D11_BLEND_OP_ADD", "D3D11_BLEND_ONE", "D3D11_BLEND_ZERO",
        "D3D11_BLEND_OP_ADD", 15)))
    back_faces = device.create_rasterizer_state(RasterizerDesc(cull_mode="D3D11_CULL_FRONT",
                                                               front_counter_clockwise=False))
    front_faces = device.create_rasterizer_state(RasterizerDesc(cull_mode="D3D11_CULL_BACK",
                                                                front_counter_clockwise=False))
    pass1 = device.create_depth_stencil_state(DepthStencilDesc(
        depth_enable=True, depth_write_mask="D3D11_DEPTH_WRITE_MASK_ZERO", depth_func="D3D11_COMPARISON_LESS",
        stencil_enable=True, back_face=DepthStencilOpDesc(
            "D3D11_STENCIL_OP_KEEP", "D3D11_STENCIL_OP_INCR", "D3D11_STENCIL_OP_KEEP", "D3D11_COMPARISON_EQUAL")))
    pass2 = device.create_depth_stencil_state(DepthStencilDesc(
        depth_enable=True, depth_write_mask="D3D11_DEPTH_WRITE_MASK_ZERO", depth_func="D3D11_COMPARISON_LESS",
        stencil_enable=True, front_face=DepthStencilOpDesc(
            "D3D11_STENCIL_OP_KEEP", "D3D11_STENCIL_OP_DECR", "D3D11_STENCIL_OP_KEEP", "D3D11_COMPARISON_EQUAL")))
    pass3 = device.create_depth_stencil_state(DepthStencilDesc(
        depth_enable=False, depth_write_mask="D3D11_DEPTH_WRITE_MASK_ZERO", stencil_enable=True,
        front_face=DepthStencilOpDesc(
            "D3D11_STENCIL_OP_KEEP", "D3D11_STENCIL_OP_KEEP", "D3D11_STENCIL_OP_DECR", "D3D11_COMPARISON_EQUAL")))

    # the G-buffer and the depth as textures, the point sampler, App. 4's Cbuffer
    light_cb = None
    context.om_set_render_targets([target], gb.depth_stencil)
    context.ia_set_input_layout(volume_layout)
    context.ia_set_vertex_buffers(0, 1, [volume_vb], [36], [0])
    context.ia_set_index_buffer(volume_ib, "DXGI_FORMAT_R32_UINT", 0)
    context.vs_set_shader(volume_vs)
    context.vs_set_constant_buffers(0, 1, [gb.cbuffer0])
    context.ps_set_shader_resources(0, 4, [gb.diffuse.srv, gb.normal.srv, gb.specular.srv, depth_srv])
    context.ps_set_samplers(0, 1, [device.create_sampler_state(SamplerDesc(filter="D3D11_FILTER_MIN_MAG_MIP_POINT"))])
    context.ps_set_constant_buffers(0, 1, [gb.lighting_constants()])
    out = {}
    for name, (shader, lights) in pictures.items():
        lighting_ps = device.create_pixel_shader(shader)
        context.clear_render_target_view(target, (0.0, 0.0, 0.0, 1.0))
        for pos, radius, light in lights:
            # per light: World = XMMatrixScaling(r, r, r) * XMMatrixTranslation(light position)
            gb.constants["wmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixMultiply(
                xm.XMMatrixScaling(radius, radius, radius), xm.XMMatrixTranslation(*pos)))
            gb.update(gb.cbuffer0, gb.constants)
            if light_cb is None:
                light_cb = gb.constant_buffer(light.dtype)
                context.ps_set_constant_buffers(1, 1, [light_cb])
            gb.update(light_cb, light)
            # pass 1: back faces, no pixel shader, no colour; stencil 0 -> 1 where the scene is in front
            context.ps_set_shader(None)
            context.om_set_blend_state(no_color, None, 0xFFFFFFFF)
            context.rs_set_state(back_faces)
            context.om_set_depth_stencil_state(pass1, 0)
            context.draw_indexed(len(sphere.indices), 0, 0)
            # pass 2: front faces; 1 -> 0 where the scene is in front of the sphere's front side
            context.rs_set_state(front_faces)
            context.om_set_depth_stencil_state(pass2, 1)
            context.draw_indexed(len(sphere.indices), 0, 0)
            # pass 3: front faces, depth off, EQUAL 1 and DECR, the lighting shader added ONE + ONE
            context.ps_set_shader(lighting_ps)
            context.om_set_blend_state(additive, None, 0xFFFFFFFF)
            context.om_set_depth_stencil_state(pass3, 1)
            context.draw_indexed(len(sphere.indices), 0, 0)
        out[name] = rgba8(back_buffer)
    return out
