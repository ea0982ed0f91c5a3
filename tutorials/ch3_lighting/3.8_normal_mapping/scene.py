"""Section 3.8 with Appendix 5: normal mapping in tangent space, Example10, Fig. 3.21 - a sphere
and a wall with the stone texture, without the normal map, with it, and with it under a light
from the other side.

Each block below is one piece of the book's C++ set-up, in the book's order, translated to
hlslpy's Device/DeviceContext (the C++ method names in snake_case, same arguments).  The two
objects are drawn into two square viewports, each a frame of Example9's camera.  The shaders
are Appendix 2's vertex shader with the structs of Sect. 3.8
(``ch3_08_vs_normalmap_structs.lesson.hlsl``) and Appendix 3's pixel shader with the corrected
normal-map fragment (``ch3_08_ps_normalmap.lesson.hlsl``, both in ``variants.json``; compiled with FLAT it ignores the
map).  The stone texture and its normal map (Fig. 3.20) are ``hlslpy.assets.stone`` and
``stone_normal_map``; tangents and binormals come from Appendix 5's CalculateTBN below.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hlslpy import assets
from hlslpy import xmath as xm
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData, Texture
from hlslpy.pipeline.states import FLT_MAX, DepthStencilDesc, RasterizerDesc, SamplerDesc
from hlslpy.tutorial import create_window, rgba8

HERE = Path(__file__).resolve().parent

# 3.8: struct VERTEX { XMFLOAT3 pos; XMFLOAT3 normal; XMFLOAT3 tangnt; XMFLOAT3 binormal;
# XMFLOAT4 color; XMFLOAT2 tex; } - 72 bytes (the book's spelling of tangnt)
VERTEX = np.dtype([("pos", "<f4", 3), ("normal", "<f4", 3), ("tangnt", "<f4", 3), ("binormal", "<f4", 3),
                   ("color", "<f4", 4), ("tex", "<f4", 2)])

# 3.1: the constant buffer CBUFFER0 as the C++ fills it - time0, the two matrices, struct LIGHT
# {color, position, direction, parametrs} and the camera position: 14 XMFLOAT4, 224 bytes
CBUFFER0 = np.dtype([("time0", "<f4", 4), ("vpmatrix", "<f4", (4, 4)), ("wmatrix", "<f4", (4, 4)),
                     ("l_color", "<f4", 4), ("l_pos", "<f4", 4), ("l_dir", "<f4", 4),
                     ("l_param", "<f4", 4), ("view_pos", "<f4", 4)])


def CalculateTBN(v0: np.ndarray, v1: np.ndarray, v2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # noqa: N802
    """Appendix 5, for every triangle at once: v0, v1, v2 are the triangles' corner VERTEXes;
    returns (normal, tangent, binormal) as XMFLOAT3 arrays, one row per triangle."""
    # two vectors in the plane of the triangle, and the same two in texture coordinates
    vector1 = xm.XMVectorSubtract(xm.XMLoadFloat3(v1["pos"]), xm.XMLoadFloat3(v0["pos"]))
    vector2 = xm.XMVectorSubtract(xm.XMLoadFloat3(v2["pos"]), xm.XMLoadFloat3(v0["pos"]))
    tuv = [xm.XMVectorSubtract(xm.XMLoadFloat2(v1["tex"]), xm.XMLoadFloat2(v0["tex"])),
           xm.XMVectorSubtract(xm.XMLoadFloat2(v2["tex"]), xm.XMLoadFloat2(v0["tex"]))]
    # the denominator of the tangent-space equation
    den = 1.0 / (xm.XMVectorGetX(tuv[0]) * xm.XMVectorGetY(tuv[1]) - xm.XMVectorGetX(tuv[1]) * xm.XMVectorGetY(tuv[0]))
    den = den[:, None]
    tangent_v = xm.XMVector3Normalize((xm.XMVectorGetY(tuv[1])[:, None] * vector1
                                       - xm.XMVectorGetY(tuv[0])[:, None] * vector2) * den)
    binormal_v = xm.XMVector3Normalize((xm.XMVectorGetX(tuv[0])[:, None] * vector2
                                        - xm.XMVectorGetX(tuv[1])[:, None] * vector1) * den)
    # the normal is the cross product of the tangent and the binormal
    normal_v = xm.XMVector3Normalize(xm.XMVector3Cross(tangent_v, binormal_v))
    return xm.XMStoreFloat3(normal_v), xm.XMStoreFloat3(tangent_v), xm.XMStoreFloat3(binormal_v)


def store_tbn(vertices: np.ndarray, indices: np.ndarray, *, store_normal: bool) -> None:
    """The C++ loop over the triangles: CalculateTBN(&v[i0], &v[i1], &v[i2], ...) and its results
    written into the triangle's three vertices - a vertex shared by several triangles keeps the
    frame of the last one.  ``store_normal=False`` passes normal = NULL (the vertex keeps its own)."""
    triangles = indices.reshape(-1, 3)
    normal, tangent, binormal = CalculateTBN(*(vertices[triangles[:, k]] for k in range(3)))
    last = np.full(len(vertices), -1)
    np.maximum.at(last, triangles, np.arange(len(triangles))[:, None])   # the last triangle of each vertex
    used = last >= 0
    vertices["tangnt"][used] = tangent[last[used]]
    vertices["binormal"][used] = binormal[last[used]]
    if store_normal:
        vertices["normal"][used] = normal[last[used]]


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # 2.2 / App. 1: the device, the back buffer (R8G8B8A8_UNORM) and the depth buffer
    device, context, back_buffer, target, depth_stencil = create_window(width, height)
    # two square viewports side by side: the sphere on the left, the wall on the right
    size = min(width // 2, height)
    x0, y0 = (width - 2 * size) // 2, (height - size) // 2
    panels = [Viewport(x0, y0, size, size, 0.0, 1.0), Viewport(x0 + size, y0, size, size, 0.0, 1.0)]

    # the objects as arrays of VERTEX: the 1600-triangle sphere of Example9 (its own smooth
    # normals), and a stone wall facing the camera, 2.4 x 2.4, two texture repeats each way (this
    # camera shows world +x on the left, so u grows towards -x and v downwards)
    sphere = assets.sphere(1600)
    sphere_vertices = np.zeros(sphere.vertex_count, VERTEX)
    sphere_vertices["pos"], sphere_vertices["normal"] = sphere.positions, sphere.normals
    sphere_vertices["color"], sphere_vertices["tex"] = sphere.colors, sphere.texcoords
    sphere_indices = np.asarray(sphere.indices, np.uint32)
    wall_vertices = np.zeros(4, VERTEX)
    wall_vertices["pos"] = [(1.2, 1.2, 0.0), (-1.2, 1.2, 0.0), (1.2, -1.2, 0.0), (-1.2, -1.2, 0.0)]
    wall_vertices["color"] = (1.0, 1.0, 1.0, 1.0)
    wall_vertices["tex"] = [(0.0, 0.0), (2.0, 0.0), (0.0, 2.0), (2.0, 2.0)]
    wall_indices = np.array([0, 1, 2, 2, 1, 3], np.uint32)
    # App. 5: tangent, binormal (and for the wall also the normal) of every triangle
    store_tbn(sphere_vertices, sphere_indices, store_normal=False)
    store_tbn(wall_vertices, wall_indices, store_normal=True)

    # 2.3: one vertex and one index buffer per object
    def buffers(vertices: np.ndarray, indices: np.ndarray):
        vbuffer = device.create_buffer(
            BufferDesc(byte_width=vertices.nbytes, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_VERTEX_BUFFER",
                       cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0),
            SubresourceData(vertices))
        ibuffer = device.create_buffer(
            BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
            SubresourceData(indices))
        return vbuffer, ibuffer, len(indices)

    objects = [buffers(sphere_vertices, sphere_indices), buffers(wall_vertices, wall_indices)]

    # 3.8: the vertex shader and the layout with desc[2] = TANGENT and desc[3] = BINORMAL
    vs = device.create_vertex_shader(lesson.compile_variant("ch3_08_vs_normalmap_structs.lesson.hlsl",
                                                            profile="vs_5_0"))
    layout = device.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("NORMAL", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TANGENT", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("BINORMAL", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ], vs)
    # the pixel shader with the normal map, and the same one compiled with FLAT (without it)
    source = "ch3_08_ps_normalmap.lesson.hlsl"
    ps_mapped = device.create_pixel_shader(lesson.compile_variant(source, profile="ps_5_0"))
    ps_flat = device.create_pixel_shader(lesson.compile_variant(source, profile="ps_5_0", defines={"FLAT": "1"}))

    # Fig. 3.20: the stone texture (t0) and its normal map (t1), each with its mip chain, and the
    # linear/wrap sampler of Sect. 2.9 in s0
    stone = device.create_shader_resource_view(
        Texture.from_image(assets.stone(256), format="DXGI_FORMAT_R8G8B8A8_UNORM", mips=0))
    normal_map = device.create_shader_resource_view(
        Texture.from_image(assets.stone_normal_map(256), format="DXGI_FORMAT_R8G8B8A8_UNORM", mips=0))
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

    # Example9's camera at (0, 0, 3) looking along -z, FovLH(XM_PIDIV4, 1.0f, 0.1f, 100.0f) (square
    # panels); the objects stay at the origin, world = identity (the VS passes T and B unchanged)
    pos, at, up = xm.XMFLOAT3(0.0, 0.0, 3.0), xm.XMFLOAT3(0.0, 0.0, -1.0), xm.XMFLOAT3(0.0, 1.0, 0.0)
    view = xm.XMMatrixLookAtLH(xm.XMLoadFloat3(pos), xm.XMVectorAdd(xm.XMLoadFloat3(at), xm.XMLoadFloat3(pos)),
                               xm.XMLoadFloat3(up))
    project = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV4, 1.0, 0.1, 100.0)
    constants = np.zeros((), CBUFFER0)
    constants["time0"] = (time * 60.0, 0.0, 0.0, 0.0)
    constants["vpmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixMultiply(view, project))
    constants["wmatrix"] = xm.XMStoreFloat4x4(xm.XMMatrixIdentity())
    constants["l_color"] = (1.0, 1.0, 1.0, 1.0)
    constants["l_dir"] = xm.XMVector3Normalize(xm.XMVectorSet(-1.0, 0.0, 0.0, 0.0))
    constants["l_param"] = (1.0, 0.0, 0.0, 0.0)
    constants["view_pos"] = (*pos, 1.0)

    # the frames: for each picture the light's position, then per object its buffers and a
    # DrawIndexed into its viewport
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.ia_set_input_layout(layout)
    context.vs_set_shader(vs)
    context.vs_set_constant_buffers(0, 1, [cbuffer0])
    context.ps_set_shader_resources(0, 2, [stone, normal_map])
    context.ps_set_samplers(0, 1, [sampler])
    pictures = {}
    # Example9's light at (1.8, 1.8, 3.0) - up and to the left - and the same mirrored, down right
    for name, ps, light in (("without_normal_map", ps_flat, (1.8, 1.8, 3.0)),
                            ("with_normal_map", ps_mapped, (1.8, 1.8, 3.0)),
                            ("light_from_below_right", ps_mapped, (-1.8, -1.8, 3.0))):
        constants["l_pos"] = (*light, 1.0)
        mapped = context.map(cbuffer0, 0, "D3D11_MAP_WRITE_DISCARD")
        mapped.write(constants)                                    # memcpy, no XMMatrixTranspose
        context.unmap(cbuffer0, 0)
        context.clear_render_target_view(target, (0.0, 0.0, 0.0, 1.0))
        context.clear_depth_stencil_view(depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
        context.ps_set_shader(ps)
        for panel, (vbuffer, ibuffer, count) in zip(panels, objects, strict=True):
            context.rs_set_viewports([panel])
            context.ia_set_vertex_buffers(0, 1, [vbuffer], [VERTEX.itemsize], [0])
            context.ia_set_index_buffer(ibuffer, "DXGI_FORMAT_R32_UINT", 0)
            context.draw_indexed(count, 0, 0)
        pictures[name] = rgba8(back_buffer)
    return pictures
