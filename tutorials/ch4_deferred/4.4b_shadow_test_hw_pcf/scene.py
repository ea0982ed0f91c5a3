"""Section 4.4: the shadow test and hardware PCF, Figs. 4.13 and 4.19.

Each block below is one piece of the book's C++ set-up, in the book's order, translated to
hlslpy's Device/DeviceContext (the C++ method names in snake_case, same arguments): the shadow
pass of lesson 4.4 (Appendix 7's three shaders into the linear and depth cubes, with the bias of
the rasterizer state), the G-buffer pass of lesson 4.1 (the chapter's ``gbuffer.py``) and the
lighting pass - one point light, additive blending over the cleared sRGB target, with
``ch4_04_ps_shadow_pcf_hw.lesson.hlsl`` (``variants.json``: lesson 4.2's Cook-Torrance point
light with the fragments of Sect. 4.4, verbatim).  The light's sphere holds the whole room and the camera, so
its volume is drawn as the full-window quad (lesson 4.2, "camera inside a light").

Pictures: ``hard`` - the comparison sampler with COMPARISON_MIN_MAG_MIP_POINT, one comparison per
pixel, stair-stepped shadow edges (Fig. 4.19, a); ``hw_pcf`` - COMPARISON_MIN_MAG_MIP_LINEAR, the
four-texel comparison filter, smoothed edges (Fig. 4.19, b).  Lesson 4.4c calls ``render_room``
with the pixel shaders of Appendix 8.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import hlslpy
from hlslpy import assets
from hlslpy import xmath as xm
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.ia import InputElementDesc
from hlslpy.pipeline.resources import (
    BufferDesc,
    DepthStencilViewDesc,
    ShaderResourceViewDesc,
    SubresourceData,
    Texture2DDesc,
)
from hlslpy.pipeline.states import (
    BlendDesc,
    DepthStencilDesc,
    RasterizerDesc,
    RenderTargetBlendDesc,
    SamplerDesc,
)
from hlslpy.tutorial import rgba8

# App. 7: cbuffer Light (b3)
LIGHT = np.dtype([(k, "<f4", 4) for k in ("position", "direction", "lambient", "ldiffuse", "lspecular",
                                          "attenuation", "type", "shadow")])

LIGHT_POS = (1.3, 3.4, 1.6)         # under the ceiling (y = 4), behind and right of the objects
LIGHT_COLOR = (30.0, 28.0, 25.0)    # warm white; Cook-Torrance divides the diffuse part by pi
NEAR, FAR = 0.05, 10.0
RADIUS = FAR                        # attenuation.z: the cube stores distance / radius
SHADOW_RESOLUTION = 256
# 4.4: the shadow pass's rasterizer bias against acne (D16: one unit is 1/65536 of the depth range)
DEPTH_BIAS, DEPTH_BIAS_CLAMP, SLOPE_SCALED_DEPTH_BIAS = 8, 0.0, 1.5
ROOM_MATERIALS = {"floor": 0, "ceiling": 4, "left_wall": 4, "right_wall": 4, "far_wall": 4, "near_wall": 4}


def room_items(gbuffer):
    """The room of 4.4: an 8 x 4 x 8 box seen from inside around the origin (the corridor asset,
    one draw per surface) and the objects of assets.scene_objects() on its floor."""
    room = assets.corridor(8.0, 8.0, 4.0, cell=2.0)
    shift = xm.XMMatrixTranslation(0.0, 0.0, -4.0)
    items = [gbuffer.Item(room, shift, room.groups[name], ROOM_MATERIALS[name]) for name in room.groups]
    items += [gbuffer.Item(o.mesh, o.world, (0, len(o.mesh.indices)), o.material)
              for o in assets.scene_objects() if o.name != "floor"]
    return items


def cube_matrices():
    """App. 7: XMMatrixPerspectiveFovLH(XM_PIDIV2, 1, near, far) and the six LookAtLH views."""
    at = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))
    up = ((0, 1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1), (0, 1, 0), (0, 1, 0))
    project = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV2, 1.0, NEAR, FAR)
    pos = xm.XMVectorSet(*LIGHT_POS, 1.0)
    return [xm.XMMatrixMultiply(xm.XMMatrixLookAtLH(pos, xm.XMVectorAdd(pos, xm.XMVectorSet(*a, 0.0)),
                                                    xm.XMVectorSet(*u, 0.0)), project)
            for a, u in zip(at, up, strict=True)]


def render_room(lesson, width: int, height: int, passes: dict[str, tuple[Any, str]], *,
                shadow_resolution: int = SHADOW_RESOLUTION) -> dict[str, np.ndarray]:
    """The three passes; ``passes`` maps a picture name to (lighting pixel shader, comparison filter)."""
    gbuffer = lesson.helper("gbuffer")
    # the camera in the room's near half, looking at the objects (XM_PI/3: the room is small)
    gb = gbuffer.create(width, height, gbuffer.Camera((-0.6, 2.6, -3.6), (0.0, 0.5, 0.3), fov=xm.XM_PI / 3.0))
    device, context = gb.device, gb.context
    items = room_items(gbuffer)

    # ---- 4.4 / App. 7: the shadow pass -------------------------------------------------------
    res = shadow_resolution
    depth_cube = device.create_texture2d(Texture2DDesc(
        res, res, 1, 6, "DXGI_FORMAT_R16_TYPELESS", bind_flags="D3D11_BIND_SHADER_RESOURCE|D3D11_BIND_DEPTH_STENCIL",
        misc_flags="D3D11_RESOURCE_MISC_TEXTURECUBE"))
    device.create_shader_resource_view(depth_cube, ShaderResourceViewDesc(
        "DXGI_FORMAT_R16_UNORM", "D3D11_SRV_DIMENSION_TEXTURECUBE", most_detailed_mip=0, mip_levels=1))
    depth_dsv = device.create_depth_stencil_view(depth_cube, DepthStencilViewDesc(
        "DXGI_FORMAT_D16_UNORM", "D3D11_DSV_DIMENSION_TEXTURE2DARRAY", 0, mip_slice=0, first_array_slice=0,
        array_size=6))
    linear_cube = device.create_texture2d(Texture2DDesc(
        res, res, 1, 6, "DXGI_FORMAT_R16_UNORM", bind_flags="D3D11_BIND_SHADER_RESOURCE|D3D11_BIND_RENDER_TARGET",
        misc_flags="D3D11_RESOURCE_MISC_TEXTURECUBE"))
    linear_rtv = device.create_render_target_view(linear_cube, None)
    shadow = device.create_shader_resource_view(linear_cube, None)

    vs_shadow = device.create_vertex_shader(hlslpy.compile(lesson.listing("app7_vs_shadow_cube"), profile="vs_5_0"))
    gs_shadow = device.create_geometry_shader(hlslpy.compile(lesson.listing("app7_gs_shadow_cube"), profile="gs_5_0"))
    ps_shadow = device.create_pixel_shader(hlslpy.compile(lesson.listing("app7_ps_shadow_cube"), profile="ps_5_0"))
    shadow_layout = device.create_input_layout(gbuffer.ELEMENTS, vs_shadow)
    view_cb = gb.constant_buffer(np.stack([xm.XMStoreFloat4x4(m) for m in cube_matrices()]).astype(np.float32))
    world_cb = gb.constant_buffer(np.eye(4, dtype=np.float32))
    light = np.zeros((), LIGHT)
    light["position"] = (*LIGHT_POS, 1.0)
    light["lambient"] = (0.06, 0.06, 0.07, 1.0)
    light["ldiffuse"] = (LIGHT_COLOR[0], LIGHT_COLOR[1], LIGHT_COLOR[2], 1.0)
    light["attenuation"] = (0.1, 0.0, RADIUS, 0.0)             # l_min, -, radius
    light["shadow"] = (NEAR, FAR, 0.0, 0.0)
    light_cb = gb.constant_buffer(light)

    context.clear_render_target_view(linear_rtv, (1.0, 1.0, 1.0, 1.0))
    context.clear_depth_stencil_view(depth_dsv, "D3D11_CLEAR_DEPTH", 1.0, 0)
    context.ia_set_input_layout(shadow_layout)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.vs_set_shader(vs_shadow)
    context.vs_set_constant_buffers(2, 1, [world_cb])
    context.gs_set_shader(gs_shadow)
    context.gs_set_constant_buffers(1, 1, [view_cb])
    context.ps_set_shader(ps_shadow)
    context.ps_set_constant_buffers(3, 1, [light_cb])
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        cull_mode="D3D11_CULL_NONE", depth_bias=DEPTH_BIAS, depth_bias_clamp=DEPTH_BIAS_CLAMP,
        slope_scaled_depth_bias=SLOPE_SCALED_DEPTH_BIAS)))
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(depth_enable=True)), 0)
    context.rs_set_viewports([Viewport(0, 0, res, res, 0.0, 1.0)])
    context.om_set_render_targets(1, [linear_rtv], depth_dsv)
    gb.draw_items(items, lambda item: gb.update(world_cb, xm.XMStoreFloat4x4(item.world)))
    context.gs_set_shader(None)

    # ---- 4.1: the G-buffer pass (the chapter's gbuffer.py) -----------------------------------
    gbuffer.draw(lesson, gb, items)

    # ---- 4.2 / 4.4: the lighting pass -----------------------------------------------------------
    # an sRGB back buffer, as in lesson 4.2: the light's linear colour is encoded on write
    back_buffer = device.create_texture2d(Texture2DDesc(width, height, 1, 1, "DXGI_FORMAT_R8G8B8A8_UNORM_SRGB",
                                                        bind_flags="D3D11_BIND_RENDER_TARGET"))
    target = device.create_render_target_view(back_buffer)
    screen = assets.quad()
    quad_vertices = np.c_[screen.positions, np.zeros(screen.vertex_count)].astype(np.float32)
    quad_vb = device.create_buffer(BufferDesc(byte_width=quad_vertices.nbytes, bind_flags="D3D11_BIND_VERTEX_BUFFER"),
                                   SubresourceData(quad_vertices))
    quad_ib = device.create_buffer(BufferDesc(byte_width=4 * len(screen.indices), bind_flags="D3D11_BIND_INDEX_BUFFER"),
                                   SubresourceData(np.asarray(screen.indices, np.uint32)))
    # the light's volume as the window quad: the shadow pass's VS with an identity WORLD passes it on
    gb.update(world_cb, np.eye(4, dtype=np.float32))
    quad_layout = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0)], vs_shadow)
    # lesson 4.2's light constants (b1) for the lighting model, App. 7's Light (b3) for the shadow test
    volumes = lesson.helper("light_volumes")
    (_pos, _radius, point_light), = volumes.point_light_buffers([(LIGHT_POS, LIGHT_COLOR, RADIUS)], gb.camera.eye)
    point_light_cb = gb.constant_buffer(point_light)
    point = device.create_sampler_state(SamplerDesc(filter="D3D11_FILTER_MIN_MAG_MIP_POINT"))

    context.om_set_render_targets([target], None)
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(depth_enable=False)), 0)
    context.om_set_blend_state(device.create_blend_state(BlendDesc(render_target=RenderTargetBlendDesc(
        True, "D3D11_BLEND_ONE", "D3D11_BLEND_ONE", "D3D11_BLEND_OP_ADD", "D3D11_BLEND_ONE", "D3D11_BLEND_ZERO",
        "D3D11_BLEND_OP_ADD", 15))), None, 0xFFFFFFFF)
    context.ia_set_input_layout(quad_layout)
    context.ia_set_vertex_buffers(0, 1, [quad_vb], [12], [0])
    context.ia_set_index_buffer(quad_ib, "DXGI_FORMAT_R32_UINT", 0)
    context.vs_set_shader(vs_shadow)
    context.ps_set_constant_buffers(0, 1, [gb.lighting_constants()])
    context.ps_set_constant_buffers(1, 1, [point_light_cb])
    context.ps_set_constant_buffers(3, 1, [light_cb])
    context.ps_set_shader_resources(0, 4, [gb.diffuse.srv, gb.normal.srv, gb.specular.srv, gb.depth_srv])
    context.ps_set_shader_resources(6, 1, [shadow])
    context.ps_set_samplers(0, 1, [point])
    pictures, shaders = {}, {}
    for name, (shader, cmp_filter) in passes.items():
        # 4.4: the comparison sampler - Filter, CLAMP, ComparisonFunc LESS - in s2
        sample2 = device.create_sampler_state(SamplerDesc(
            filter=cmp_filter, address_u="D3D11_TEXTURE_ADDRESS_CLAMP", address_v="D3D11_TEXTURE_ADDRESS_CLAMP",
            address_w="D3D11_TEXTURE_ADDRESS_CLAMP", comparison_func="D3D11_COMPARISON_LESS"))
        context.ps_set_samplers(2, 1, [sample2])
        if id(shader) not in shaders:
            shaders[id(shader)] = device.create_pixel_shader(shader)
        context.ps_set_shader(shaders[id(shader)])
        context.clear_render_target_view(target, (0.0, 0.0, 0.0, 1.0))
        context.draw_indexed(len(screen.indices), 0, 0)
        pictures[name] = rgba8(back_buffer)
    return pictures


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    ps = lesson.compile_variant("ch4_04_ps_shadow_pcf_hw.lesson.hlsl", profile="ps_5_0")
    return render_room(lesson, width, height, {
        "hard": (ps, "D3D11_FILTER_COMPARISON_MIN_MAG_MIP_POINT"),
        "hw_pcf": (ps, "D3D11_FILTER_COMPARISON_MIN_MAG_MIP_LINEAR"),
    })
