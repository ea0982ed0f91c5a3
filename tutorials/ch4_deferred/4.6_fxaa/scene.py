"""Section 4.6 with Appendix 10: FXAA as a post-process, Figs. 4.24 and 4.26.

Each block below is one piece of the C++ set-up, in the book's order, translated to hlslpy's
Device/DeviceContext (the C++ method names in snake_case, same arguments).  The scene - the
cubes and spheres of chapter 4 with flat vertex colours (the 2.10 shaders, no lighting, no
anti-aliasing) - is rendered into an offscreen R8G8B8A8 texture; a full-window quad then runs
Appendix 10's pixel shader on it into the back buffer.  Three pictures: ``without_fxaa`` (the
offscreen texture itself, Fig. 4.24, a), ``with_fxaa`` (Appendix 10 unchanged, Fig. 4.24, b /
4.26) and ``with_fxaa_gamma22`` (the second toGamma of Sect. 4.6, ``lin^(1/2.2)``, in
``app10_ps_fxaa_gamma22.lesson.hlsl``).  The vertex colours are 0 or 1 except on the spheres'
yellow, so both gamma curves leave the flat areas as they are and only the blended edge pixels
show the difference between them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import hlslpy
from hlslpy import assets
from hlslpy import xmath as xm
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData, Texture2DDesc
from hlslpy.pipeline.states import FLT_MAX, DepthStencilDesc, RasterizerDesc, SamplerDesc
from hlslpy.tutorial import rgba8

HERE = Path(__file__).resolve().parent


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM), the depth buffer
    device, context = hlslpy.create_device()
    back_buffer = device.create_texture2d(Texture2DDesc(width, height, 1, 1, "DXGI_FORMAT_R8G8B8A8_UNORM",
                                                        bind_flags="D3D11_BIND_RENDER_TARGET"))
    back_target = device.create_render_target_view(back_buffer)
    depth = device.create_texture2d(Texture2DDesc(width, height, 1, 1, "DXGI_FORMAT_D24_UNORM_S8_UINT",
                                                  bind_flags="D3D11_BIND_DEPTH_STENCIL"))
    depth_stencil = device.create_depth_stencil_view(depth)
    context.rs_set_viewports([Viewport(0, 0, width, height, 0.0, 1.0)])

    # 4.1 / 4.6: the offscreen texture the scene is rendered into (linear colour), a render
    # target and a shader resource at once: R8G8B8A8_UNORM, BIND_SHADER_RESOURCE | BIND_RENDER_TARGET
    scene_texture = device.create_texture2d(Texture2DDesc(
        width, height, 1, 1, "DXGI_FORMAT_R8G8B8A8_UNORM",
        bind_flags="D3D11_BIND_SHADER_RESOURCE|D3D11_BIND_RENDER_TARGET"))
    scene_target = device.create_render_target_view(scene_texture)
    scene_view = device.create_shader_resource_view(scene_texture)

    # 2.10: the scene shaders - the MVP vertex shader and the pixel shader without texturing;
    # struct VERTEX { XMFLOAT3 pos; XMFLOAT4 color; XMFLOAT2 tex; }
    vs_scene = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch2_10_vs_mvp"), profile="vs_5_0"))
    elements_3d = [
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ]
    layout_3d = device.create_input_layout(elements_3d, vs_scene)
    ps_scene = device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_10_ps_color"), profile="ps_5_0"))

    # the objects of the chapter-4 scene: the floor (white), the cubes (the 2.10 face colours)
    # and the spheres, here pure yellow; one vertex and one index buffer per object
    objects = []
    for obj in assets.scene_objects():
        mesh = obj.mesh
        if mesh.name.startswith("sphere"):
            mesh = mesh.with_attributes(COLOR=np.tile((1.0, 1.0, 0.0, 1.0), (mesh.vertex_count, 1)))
        vertices = mesh.interleaved(elements_3d)
        vbuffer = device.create_buffer(
            BufferDesc(byte_width=len(vertices), usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_VERTEX_BUFFER"),
            SubresourceData(vertices))
        indices = np.asarray(mesh.indices, np.uint32)
        ibuffer = device.create_buffer(
            BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
            SubresourceData(indices))
        objects.append((vbuffer, len(vertices) // mesh.vertex_count, ibuffer, len(indices), obj.world))

    # 2.10: CBUFFER0 (time0, vpmatrix, wmatrix), nine XMFLOAT4, DYNAMIC
    cbuffer0 = device.create_buffer(
        BufferDesc(byte_width=16 * 9, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0))

    # 2.9: the pass-through vertex shader with texture coordinates (SV_POSITION, COLOR0,
    # TEXCOORD0), its 2D layout and the full-window quad; its cbuffer TIME in b0 (screen_quad.py)
    quad = lesson.helper("screen_quad").create(lesson, device)

    # App. 10: the FXAA pixel shader as printed (sRGB toGamma) and with the pow(1/2.2) toGamma
    ps_fxaa = device.create_pixel_shader(hlslpy.compile(lesson.listing("app10_ps_fxaa"), profile="ps_5_0"))
    ps_fxaa_22 = device.create_pixel_shader(lesson.compile_variant("app10_ps_fxaa_gamma22.lesson.hlsl",
                                                                   profile="ps_5_0"))
    # App. 10: cbuffer Null in b0 - the resolution in pixels (float2, padded to 16 bytes)
    null_buffer = device.create_buffer(
        BufferDesc(byte_width=16, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_CONSTANT_BUFFER"),
        SubresourceData(np.array([width, height, 0.0, 0.0], np.float32)))
    # 4.6: hardware filtering must be on - MIN_MAG_MIP_LINEAR, CLAMP (shaderTexture in t0,
    # SampleType in s0: the listing gives them no registers)
    linear_clamp = device.create_sampler_state(SamplerDesc(
        filter="D3D11_FILTER_MIN_MAG_MIP_LINEAR", address_u="D3D11_TEXTURE_ADDRESS_CLAMP",
        address_v="D3D11_TEXTURE_ADDRESS_CLAMP", address_w="D3D11_TEXTURE_ADDRESS_CLAMP", mip_lod_bias=0.0,
        max_anisotropy=1, comparison_func="D3D11_COMPARISON_ALWAYS", border_color=(0.0, 0.0, 0.0, 0.0),
        min_lod=0.0, max_lod=FLT_MAX))

    # 2.4 / 2.10: no culling, no multisampling; the depth test on for the scene, off for the quad
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        fill_mode="D3D11_FILL_SOLID", cull_mode="D3D11_CULL_NONE", front_counter_clockwise=False,
        depth_bias=0, depth_bias_clamp=0.0, slope_scaled_depth_bias=0.0, depth_clip_enable=True,
        scissor_enable=False, multisample_enable=False, antialiased_line_enable=False)))
    depth_on = device.create_depth_stencil_state(DepthStencilDesc(depth_enable=True))
    depth_off = device.create_depth_stencil_state(DepthStencilDesc(depth_enable=False))

    # the camera of the chapter-4 scene: at (0, 2.5, -6) looking at (0, 0.6, 0)
    view = xm.XMMatrixLookAtLH(xm.XMVectorSet(0.0, 2.5, -6.0, 1.0), xm.XMVectorSet(0.0, 0.6, 0.0, 1.0),
                               xm.XMVectorSet(0.0, 1.0, 0.0, 0.0))
    project = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV4, width / height, 0.1, 100.0)
    view_project = xm.XMStoreFloat4x4(xm.XMMatrixMultiply(view, project))

    # pass 1: the scene into the offscreen texture
    context.om_set_render_targets([scene_target], depth_stencil)
    context.om_set_depth_stencil_state(depth_on, 0)
    context.clear_render_target_view(scene_target, (0.0, 0.0, 0.0, 1.0))
    context.clear_depth_stencil_view(depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.ia_set_input_layout(layout_3d)
    context.vs_set_shader(vs_scene)
    context.vs_set_constant_buffers(0, 1, [cbuffer0])
    context.ps_set_shader(ps_scene)
    for vbuffer, stride, ibuffer, count, world in objects:
        mapped = context.map(cbuffer0, 0, "D3D11_MAP_WRITE_DISCARD", 0)
        temp = mapped.as_array(np.float32)
        temp[0] = time * 60.0
        temp[4:20] = view_project.ravel()                          # no XMMatrixTranspose
        temp[20:36] = xm.XMStoreFloat4x4(world).ravel()
        context.unmap(cbuffer0, 0)
        context.ia_set_vertex_buffers(0, 1, [vbuffer], [stride], [0])
        context.ia_set_index_buffer(ibuffer, "DXGI_FORMAT_R32_UINT", 0)
        context.draw_indexed(count, 0, 0)
    pictures = {"without_fxaa": rgba8(scene_texture)}

    # pass 2: the full-window quad into the back buffer, the scene texture in t0, the linear
    # sampler in s0, cbuffer Null in b0; once per FXAA shader
    context.om_set_render_targets([back_target], None)
    context.om_set_depth_stencil_state(depth_off, 0)
    quad.bind(context)
    context.ps_set_shader_resources(0, 1, [scene_view])
    context.ps_set_samplers(0, 1, [linear_clamp])
    context.ps_set_constant_buffers(0, 1, [null_buffer])
    for name, ps in (("with_fxaa", ps_fxaa), ("with_fxaa_gamma22", ps_fxaa_22)):
        context.clear_render_target_view(back_target, (0.0, 0.0, 0.0, 1.0))
        context.ps_set_shader(ps)
        quad.draw(context)
        pictures[name] = rgba8(back_buffer)
    return pictures
