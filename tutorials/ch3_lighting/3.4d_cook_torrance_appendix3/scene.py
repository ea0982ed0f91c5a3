"""Section 3.4 and Appendix 3: the complete Cook-Torrance pixel shader on the sphere of
Example9, Fig. 3.11.

Each block below is one piece of the book's C++ set-up, in the book's order, translated to
hlslpy's Device/DeviceContext (the C++ method names in snake_case, same arguments).  Both
shaders are the book's listings as printed: Appendix 2's vertex shader and Appendix 3's pixel
shader with its own material (albedo (0.6, 0.48, 0.36), F0 0.04, Km 0, roughness 0.3, a faint
ambient).  The author's texture wood2.dds is not in the book; ``wood_texture`` below makes a
wood-like stand-in from a formula.
"""

from __future__ import annotations

import numpy as np

import hlslpy
from hlslpy import assets
from hlslpy import xmath as xm
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData, Texture, Texture2DDesc
from hlslpy.pipeline.states import FLT_MAX, DepthStencilDesc, RasterizerDesc, SamplerDesc
from hlslpy.tutorial import rgba8

# 3.1: the constant buffer CBUFFER0 as the C++ fills it - time0, the two matrices, struct LIGHT
# {color, position, direction, parametrs} and the camera position: 14 XMFLOAT4, 224 bytes
CBUFFER0 = np.dtype([("time0", "<f4", 4), ("vpmatrix", "<f4", (4, 4)), ("wmatrix", "<f4", (4, 4)),
                     ("l_color", "<f4", 4), ("l_pos", "<f4", 4), ("l_dir", "<f4", 4),
                     ("l_param", "<f4", 4), ("view_pos", "<f4", 4)])


def wood_texture(size: int = 256) -> np.ndarray:
    """A stand-in for wood2.dds: brown growth rings running down the texture with a gentle
    waviness and fine grain, seamless in u and v (WRAP), as RGBA8 texels."""
    rng = np.random.default_rng(9)
    v, u = np.meshgrid((np.arange(size) + 0.5) / size, (np.arange(size) + 0.5) / size, indexing="ij")
    wave = np.zeros_like(u)
    for k in range(5):                                   # a few sines of whole periods: it tiles
        fu, fv = rng.integers(0, 3), rng.integers(1, 4)
        wave += np.sin(2 * np.pi * (fu * u + fv * v) + rng.uniform(0, 2 * np.pi)) / (k + 1.5)
    rings = 20 * u + 0.3 * wave
    late = ((rings - np.floor(rings)) ** 2.5)[..., None]  # 0 early wood (light) .. 1 late wood (dark)
    grain = 1 + 0.05 * np.sin(2 * np.pi * (96 * u + 4 * wave))[..., None]
    rgb = np.clip((np.array([0.78, 0.56, 0.34]) * (1 - late) + np.array([0.45, 0.27, 0.13]) * late) * grain, 0, 1)
    return (np.concatenate([rgb, np.ones_like(rgb[..., :1])], axis=-1) * 255 + 0.5).astype(np.uint8)


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM), the depth buffer, the viewport
    device, context = hlslpy.create_device()
    back_buffer = device.create_texture2d(Texture2DDesc(width, height, 1, 1, "DXGI_FORMAT_R8G8B8A8_UNORM",
                                                        bind_flags="D3D11_BIND_RENDER_TARGET"))
    target = device.create_render_target_view(back_buffer)
    depth = device.create_texture2d(Texture2DDesc(width, height, 1, 1, "DXGI_FORMAT_D24_UNORM_S8_UINT",
                                                  bind_flags="D3D11_BIND_DEPTH_STENCIL"))
    depth_stencil = device.create_depth_stencil_view(depth)
    context.om_set_render_targets([target], depth_stencil)
    # the viewport: the window's centred square, because the projection's AspectRatio is 1.0f
    # as the book prints it (a 4:3 viewport would stretch the sphere by 4/3 horizontally)
    size = min(width, height)
    context.rs_set_viewports([Viewport((width - size) // 2, (height - size) // 2, size, size, 0.0, 1.0)])

    # 3.1: struct VERTEX { XMFLOAT3 pos; XMFLOAT3 normal; XMFLOAT4 color; XMFLOAT2 tex; } (48 bytes)
    # for the sphere of Figs. 1.1/1.4: 1600 triangles, 861 vertices, the author's CreateSphere
    sphere = assets.sphere(1600)
    vertices = np.hstack([sphere.positions, sphere.normals, sphere.colors, sphere.texcoords]).astype(np.float32)
    vbuffer = device.create_buffer(
        BufferDesc(byte_width=vertices.nbytes, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_VERTEX_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(vertices))
    indices = np.asarray(sphere.indices, np.uint32)
    ibuffer = device.create_buffer(
        BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
        SubresourceData(indices))

    # 3.4: "the vertex shader remains unchanged" - Appendix 2's - with the 4-element layout
    vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("app2_vs_phong"), profile="vs_5_0"))
    layout = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("NORMAL", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ], vs)
    # App. 3: the Cook-Torrance pixel shader
    ps = device.create_pixel_shader(hlslpy.compile(lesson.listing("app3_ps_cook_torrance"), profile="ps_5_0"))

    # 2.9 / App. 3: the texture in t0 (LoadFromDDSFile("wood2.dds") + CreateShaderResourceView,
    # with its mip chain) and the sampler of Sect. 2.9 in s0: MIN_MAG_MIP_LINEAR, WRAP
    texture = Texture.from_image(wood_texture(), format="DXGI_FORMAT_R8G8B8A8_UNORM", mips=0)
    texture_view = device.create_shader_resource_view(texture)
    sampler = device.create_sampler_state(SamplerDesc(
        filter="D3D11_FILTER_MIN_MAG_MIP_LINEAR", address_u="D3D11_TEXTURE_ADDRESS_WRAP",
        address_v="D3D11_TEXTURE_ADDRESS_WRAP", address_w="D3D11_TEXTURE_ADDRESS_WRAP", mip_lod_bias=0.0,
        max_anisotropy=1, comparison_func="D3D11_COMPARISON_ALWAYS", border_color=(0.0, 0.0, 0.0, 0.0),
        min_lod=0.0, max_lod=FLT_MAX))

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
    # FovLH(XM_PIDIV4, 1.0f, 0.1f, 100.0f) as in the book
    pos, at, up = xm.XMFLOAT3(0.0, 0.0, 3.0), xm.XMFLOAT3(0.0, 0.0, -1.0), xm.XMFLOAT3(0.0, 1.0, 0.0)
    view = xm.XMMatrixLookAtLH(xm.XMLoadFloat3(pos), xm.XMVectorAdd(xm.XMLoadFloat3(at), xm.XMLoadFloat3(pos)),
                               xm.XMLoadFloat3(up))
    project = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV4, 1.0, 0.1, 100.0)
    constants = np.zeros((), CBUFFER0)
    constants["time0"] = (time * 60.0, 0.0, 0.0, 0.0)
    constants["vpmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixMultiply(view, project))
    constants["wmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixIdentity())
    # 3.1: LIGHT - a white point light at (1.8, 1.8, 3.0): up, left (world +x) and towards the camera
    constants["l_color"] = (1.0, 1.0, 1.0, 1.0)
    constants["l_pos"] = (1.8, 1.8, 3.0, 1.0)
    constants["l_dir"] = xm.XMVector3Normalize(xm.XMVectorSet(-1.0, 0.0, 0.0, 0.0))
    constants["l_param"] = (1.0, 0.0, 0.0, 0.0)
    constants["view_pos"] = (*pos, 1.0)
    mapped = context.map(cbuffer0, 0, "D3D11_MAP_WRITE_DISCARD")
    mapped.write(constants)                                        # memcpy, no XMMatrixTranspose
    context.unmap(cbuffer0, 0)

    # the frame: clear, bind, DrawIndexed(4800, 0, 0)
    context.clear_render_target_view(target, (0.0, 0.0, 0.0, 1.0))
    context.clear_depth_stencil_view(depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
    context.ia_set_vertex_buffers(0, 1, [vbuffer], [vertices.itemsize * 12], [0])
    context.ia_set_index_buffer(ibuffer, "DXGI_FORMAT_R32_UINT", 0)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.ia_set_input_layout(layout)
    context.vs_set_shader(vs)
    context.vs_set_constant_buffers(0, 1, [cbuffer0])
    context.ps_set_shader(ps)
    context.ps_set_shader_resources(0, 1, [texture_view])
    context.ps_set_samplers(0, 1, [sampler])
    context.draw_indexed(len(indices), 0, 0)
    return {"cook_torrance": rgba8(back_buffer)}
