"""Section 3.5: light attenuation with a radius - a corridor lit by a row of point lights,
Fig. 3.13, a-c, for three pairs (l_min, l_max).

Each block below is one piece of the C++ set-up, in the order of the book's examples,
translated to hlslpy's Device/DeviceContext (the C++ method names in snake_case, same
arguments).  The book prints neither the corridor nor its numbers: the corridor is three
sections of ``hlslpy.assets.corridor`` (a floor and two walls, stone-textured, 8 units long
each), with a light hanging in the middle of each section under the missing ceiling.  The
shaders are Appendix 2's vertex shader passing the world positions on
(``app2_vs_phong.lesson.hlsl``) and Appendix 3's pixel shader with the attenuation fragment
(``ch3_05_hlsl_attenuation.lesson.hlsl``).  CBUFFER0 holds one light, so each section is drawn
with its own light: l_max is at most half a section, so a light adds nothing beyond its own
section (Katt is 0 from l_max on) and the picture is the one all three lights would give.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hlslpy import assets
from hlslpy import xmath as xm
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData, Texture
from hlslpy.pipeline.states import FLT_MAX, DepthStencilDesc, RasterizerDesc, SamplerDesc
from hlslpy.tutorial import create_window, rgba8

HERE = Path(__file__).resolve().parent
SECTIONS = (0.0, 8.0, 16.0)            # where each 8-unit section starts along z; its light at z + 4
# Fig. 3.13, a-c: (l_min, l_max) - a short radius, a long one, a long one with a large source
PARAMETERS = {"short_radius": (0.5, 2.5), "long_radius": (0.5, 4.0), "large_source": (2.5, 4.0)}

# 3.1: the constant buffer CBUFFER0 as the C++ fills it - time0, the two matrices, struct LIGHT
# {color, position, direction, parametrs} and the camera position: 14 XMFLOAT4, 224 bytes
CBUFFER0 = np.dtype([("time0", "<f4", 4), ("vpmatrix", "<f4", (4, 4)), ("wmatrix", "<f4", (4, 4)),
                     ("l_color", "<f4", 4), ("l_pos", "<f4", 4), ("l_dir", "<f4", 4),
                     ("l_param", "<f4", 4), ("view_pos", "<f4", 4)])


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM), the depth buffer, the viewport
    device, context, back_buffer, target, depth_stencil = create_window(width, height)

    # 3.1: struct VERTEX { XMFLOAT3 pos; XMFLOAT3 normal; XMFLOAT4 color; XMFLOAT2 tex; } (48 bytes)
    # for a corridor section: 8 long, 3 wide, 2.5 high, normals inwards, a texture repeat per unit
    corridor = assets.corridor(8.0, 3.0, 2.5, cell=0.5, tile=1.0, closed=False)
    vertices = np.hstack([corridor.positions, corridor.normals, corridor.colors,
                          corridor.texcoords]).astype(np.float32)
    vbuffer = device.create_buffer(
        BufferDesc(byte_width=vertices.nbytes, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_VERTEX_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
        SubresourceData(vertices))
    indices = np.asarray(corridor.indices, np.uint32)
    ibuffer = device.create_buffer(
        BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
        SubresourceData(indices))
    surfaces = [corridor.groups[name] for name in ("floor", "left_wall", "right_wall")]   # (start, count)

    # the shaders and the 4-element layout of Sect. 3.1
    vs = device.create_vertex_shader(lesson.compile_variant("app2_vs_phong.lesson.hlsl", profile="vs_5_0"))
    layout = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("NORMAL", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ], vs)
    ps = device.create_pixel_shader(lesson.compile_variant("ch3_05_hlsl_attenuation.lesson.hlsl", profile="ps_5_0"))

    # 2.9: the stone texture in t0 (with its mip chain) and the linear/wrap sampler in s0
    texture = Texture.from_image(assets.stone(256), format="DXGI_FORMAT_R8G8B8A8_UNORM", mips=0)
    texture_view = device.create_shader_resource_view(texture)
    sampler = device.create_sampler_state(SamplerDesc(
        filter="D3D11_FILTER_MIN_MAG_MIP_LINEAR", address_u="D3D11_TEXTURE_ADDRESS_WRAP",
        address_v="D3D11_TEXTURE_ADDRESS_WRAP", address_w="D3D11_TEXTURE_ADDRESS_WRAP", mip_lod_bias=0.0,
        max_anisotropy=1, comparison_func="D3D11_COMPARISON_ALWAYS", border_color=(0.0, 0.0, 0.0, 0.0),
        min_lod=0.0, max_lod=FLT_MAX))

    # 3.1: the constant buffer, ByteWidth sizeof(XMFLOAT4)*14, DYNAMIC, CPU write - now read by
    # the pixel shader too (the light's l_color, l_param)
    cbuffer0 = device.create_buffer(
        BufferDesc(byte_width=CBUFFER0.itemsize, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0))

    # 2.4 / 2.10: no culling, the depth test on
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        fill_mode="D3D11_FILL_SOLID", cull_mode="D3D11_CULL_NONE", front_counter_clockwise=False,
        depth_bias=0, depth_bias_clamp=0.0, slope_scaled_depth_bias=0.0, depth_clip_enable=True,
        scissor_enable=False, multisample_enable=False, antialiased_line_enable=False)))
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(depth_enable=True)), 0)

    # the camera at one end of the corridor, at eye height, looking down its length (+z)
    pos, at, up = xm.XMFLOAT3(0.0, 1.5, 0.5), xm.XMFLOAT3(0.0, -0.1, 1.0), xm.XMFLOAT3(0.0, 1.0, 0.0)
    view = xm.XMMatrixLookAtLH(xm.XMLoadFloat3(pos), xm.XMVectorAdd(xm.XMLoadFloat3(at), xm.XMLoadFloat3(pos)),
                               xm.XMLoadFloat3(up))
    project = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV4, width / height, 0.1, 100.0)
    constants = np.zeros((), CBUFFER0)
    constants["time0"] = (time * 60.0, 0.0, 0.0, 0.0)
    constants["vpmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixMultiply(view, project))
    # 3.1: LIGHT - white, 6 times as bright as (1, 1, 1) so that the floor under a light is well
    # lit through 1/(d^2 + 1) and Appendix 3's albedo/pi; a point light (type 1) keeps l_min and
    # l_max in the components of parametrs that a spot light's phi and theta would use
    constants["l_color"] = (6.0, 6.0, 6.0, 1.0)
    constants["l_dir"] = xm.XMVector3Normalize(xm.XMVectorSet(0.0, -1.0, 0.0, 0.0))
    constants["view_pos"] = (*pos, 1.0)

    # the frames: for each section Map/Unmap CBUFFER0 (its world matrix and its light) and
    # DrawIndexed its floor and walls
    context.ia_set_vertex_buffers(0, 1, [vbuffer], [vertices.itemsize * 12], [0])
    context.ia_set_index_buffer(ibuffer, "DXGI_FORMAT_R32_UINT", 0)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.ia_set_input_layout(layout)
    context.vs_set_shader(vs)
    context.vs_set_constant_buffers(0, 1, [cbuffer0])
    context.ps_set_shader(ps)
    context.ps_set_constant_buffers(0, 1, [cbuffer0])
    context.ps_set_shader_resources(0, 1, [texture_view])
    context.ps_set_samplers(0, 1, [sampler])
    pictures = {}
    for name, (l_min, l_max) in PARAMETERS.items():
        context.clear_render_target_view(target, (0.0, 0.0, 0.0, 1.0))
        context.clear_depth_stencil_view(depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
        for z in SECTIONS:
            constants["wmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixTranslation(0.0, 0.0, z))
            constants["l_pos"] = (0.0, 2.0, z + 4.0, 1.0)
            constants["l_param"] = (1.0, l_min, l_max, 0.0)
            mapped = context.map(cbuffer0, 0, "D3D11_MAP_WRITE_DISCARD")
            mapped.write(constants)
            context.unmap(cbuffer0, 0)
            for start, count in surfaces:
                context.draw_indexed(count, start, 0)
        pictures[name] = rgba8(back_buffer)
    return pictures
