"""Chapter 4's shared set-up: the G-buffer pass of Sect. 4.1 and the scenes it draws.

Every deferred lesson starts the same way: three render targets that are also textures
(diffuse + roughness, normal + material index, specular + metalness), the depth buffer of
Appendix 1 readable as a texture, Appendix 2's vertex shader with the G-buffer pixel shader of
lesson 4.1, and one draw per object with its world matrix and material.  The lessons load this
module with ``lesson.helper("gbuffer")`` and keep in their own ``scene.py`` what is particular to
them (the light passes, SSAO, shadows).  The calls are the book's C++ in snake_case, as in the
lessons.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

import hlslpy
from hlslpy import assets, tutorial
from hlslpy import xmath as xm
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import (
    BufferDesc,
    DepthStencilViewDesc,
    ShaderResourceViewDesc,
    SubresourceData,
    Texture,
    Texture2DDesc,
)
from hlslpy.pipeline.states import FLT_MAX, DepthStencilDesc, RasterizerDesc, SamplerDesc

HERE = Path(__file__).resolve().parent

# 3.1: CBUFFER0 of Appendix 2's vertex shader: time0, the two matrices, LIGHT and the camera
CBUFFER0 = np.dtype([("time0", "<f4", 4), ("vpmatrix", "<f4", (4, 4)), ("wmatrix", "<f4", (4, 4)),
                     ("l_color", "<f4", 4), ("l_pos", "<f4", 4), ("l_dir", "<f4", 4),
                     ("l_param", "<f4", 4), ("view_pos", "<f4", 4)])
# 3.6: the material of the G-buffer pixel shader in b1: specular colour, (roughness, metallic, index/1023)
MATERIAL = np.dtype([("mat_specular", "<f4", 4), ("mat_params", "<f4", 4)])
# App. 4: cbuffer Cbuffer (b0) of the lighting passes
CBUFFER = np.dtype([("resolution", "<f4", 4), ("inv_veiw_proj", "<f4", (4, 4))])

# 3.1: the lit vertex (POSITION, NORMAL, COLOR, TEXCOORD), Appendix 2's input layout
ELEMENTS = [
    InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
    InputElementDesc("NORMAL", 0, "DXGI_FORMAT_R32G32B32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                     "D3D11_INPUT_PER_VERTEX_DATA", 0),
    InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                     "D3D11_INPUT_PER_VERTEX_DATA", 0),
    InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                     "D3D11_INPUT_PER_VERTEX_DATA", 0),
]


class Item(NamedTuple):
    """One draw of a scene: a mesh, its world matrix, the index range and the material index."""

    mesh: Any
    world: Any
    indices: tuple[int, int]
    material: int


@dataclass(frozen=True)
class Camera:
    """XMMatrixLookAtLH(eye, at, +y) and XMMatrixPerspectiveFovLH(fov, width/height, near, far)."""

    eye: tuple[float, float, float]
    at: tuple[float, float, float]
    fov: float = xm.XM_PIDIV4
    near: float = 0.1
    far: float = 100.0

    def view_proj(self, width: int, height: int) -> Any:
        view = xm.XMMatrixLookAtLH(xm.XMVectorSet(*self.eye, 1.0), xm.XMVectorSet(*self.at, 1.0),
                                   xm.XMVectorSet(0.0, 1.0, 0.0, 0.0))
        return xm.XMMatrixMultiply(view, xm.XMMatrixPerspectiveFovLH(self.fov, width / height, self.near, self.far))


def _items(objects) -> list[Item]:
    return [Item(o.mesh, o.world, (0, len(o.mesh.indices)), o.material) for o in objects]


def chapter_scene() -> tuple[list[Item], Camera]:
    """The chapter-4 scene (``assets.scene_objects``: a stone floor, cubes and spheres of several
    materials) seen from (0, 2.5, -6), looking at (0, 0.6, 0)."""
    return _items(assets.scene_objects()), Camera((0.0, 2.5, -6.0), (0.0, 0.6, 0.0))


def corridor_scene() -> tuple[list[Item], Camera]:
    """Lesson 4.3's scene: a corridor 6 wide and 3 high (white walls, stone floor) with the
    chapter-4 objects without their floor 9 units down it, seen from (0, 1.6, 0.5)."""
    corridor = assets.SceneObject("corridor", assets.corridor(20.0, 6.0, 3.0), xm.XMMatrixIdentity(), 4)
    along = xm.XMMatrixTranslation(0.0, 0.0, 9.0)
    objects = [corridor] + [assets.SceneObject(o.name, o.mesh, xm.XMMatrixMultiply(o.world, along), o.material)
                            for o in assets.scene_objects() if o.name != "floor"]
    return _items(objects), Camera((0.0, 1.6, 0.5), (0.0, 0.7, 9.0))


class Target(NamedTuple):
    texture: Any
    srv: Any
    rtv: Any


@dataclass
class GBuffer:
    """The device, the G-buffer targets and depth, the camera's matrices and CBUFFER0."""

    device: Any
    context: Any
    width: int
    height: int
    camera: Camera
    diffuse: Target
    normal: Target
    specular: Target
    depth: Any
    depth_srv: Any
    depth_stencil: Any
    view_proj: Any
    constants: np.ndarray
    cbuffer0: Any
    meshes: dict[int, tuple[Any, int, Any]] = field(default_factory=dict)

    def constant_buffer(self, data: np.dtype | np.ndarray) -> Any:
        """A DYNAMIC constant buffer with CPU write (3.1), sized for ``data``, filled if given."""
        raw = np.zeros((), data) if isinstance(data, np.dtype) else np.ascontiguousarray(data)
        return self.device.create_buffer(
            BufferDesc(byte_width=raw.nbytes, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                       cpu_access_flags="D3D11_CPU_ACCESS_WRITE"), SubresourceData(raw.tobytes()))

    def update(self, buffer: Any, data: np.ndarray) -> None:
        """Map(WRITE_DISCARD), memcpy (no XMMatrixTranspose), Unmap."""
        mapped = self.context.map(buffer, 0, "D3D11_MAP_WRITE_DISCARD", 0)
        mapped.write(np.ascontiguousarray(data))
        self.context.unmap(buffer, 0)

    def target(self, fmt: str) -> Target:
        """4.1: a window-sized texture with BIND_SHADER_RESOURCE | BIND_RENDER_TARGET and both views."""
        texture = self.device.create_texture2d(Texture2DDesc(
            self.width, self.height, 1, 1, fmt, bind_flags="D3D11_BIND_SHADER_RESOURCE|D3D11_BIND_RENDER_TARGET"))
        return Target(texture, self.device.create_shader_resource_view(texture),
                      self.device.create_render_target_view(texture))

    def lighting_constants(self) -> Any:
        """App. 4's Cbuffer (b0): the window size and the inverse of view * projection."""
        cbuffer = np.zeros((), CBUFFER)
        cbuffer["resolution"] = (self.width, self.height, 0.0, 0.0)
        cbuffer["inv_veiw_proj"] = xm.XMStoreFloat4x4(xm.XMMatrixInverse(None, self.view_proj))
        return self.constant_buffer(cbuffer)

    def draw_items(self, items: list[Item], set_item) -> None:
        """One vertex and one index buffer per mesh (made once), ``set_item(item)`` before each draw."""
        for item in items:
            if id(item.mesh) not in self.meshes:
                vertices = item.mesh.interleaved(ELEMENTS)
                indices = np.asarray(item.mesh.indices, np.uint32)
                self.meshes[id(item.mesh)] = (
                    self.device.create_buffer(BufferDesc(byte_width=len(vertices),
                                                         bind_flags="D3D11_BIND_VERTEX_BUFFER"),
                                              SubresourceData(vertices)),
                    len(vertices) // item.mesh.vertex_count,
                    self.device.create_buffer(BufferDesc(byte_width=indices.nbytes,
                                                         bind_flags="D3D11_BIND_INDEX_BUFFER"),
                                              SubresourceData(indices)))
            vb, stride, ib = self.meshes[id(item.mesh)]
            set_item(item)
            self.context.ia_set_vertex_buffers(0, 1, [vb], [stride], [0])
            self.context.ia_set_index_buffer(ib, "DXGI_FORMAT_R32_UINT", 0)
            self.context.draw_indexed(item.indices[1], item.indices[0], 0)


def create(width: int, height: int, camera: Camera, *, time: float = 0.0, device=None, context=None) -> GBuffer:
    """The targets of Sect. 4.1 and the depth buffer of Appendix 1, nothing drawn yet."""
    if device is None:
        device, context = hlslpy.create_device()
    gb = GBuffer(device, context, width, height, camera, *([None] * 6), camera.view_proj(width, height),
                 np.zeros((), CBUFFER0), None)
    # 4.1: the three G-buffer targets, MipLevels 1, ArraySize 1; the normal target in R16G16B16A16_FLOAT
    gb.diffuse = gb.target("DXGI_FORMAT_R8G8B8A8_UNORM")
    gb.normal = gb.target("DXGI_FORMAT_R16G16B16A16_FLOAT")
    gb.specular = gb.target("DXGI_FORMAT_R8G8B8A8_UNORM")
    # App. 1 / 4.2: the depth buffer readable as a texture - R24G8_TYPELESS, a shader-resource view
    # R24_UNORM_X8_TYPELESS and a depth-stencil view D24_UNORM_S8_UINT (24 bits of depth, 8 of stencil)
    gb.depth = device.create_texture2d(Texture2DDesc(width, height, 1, 1, "DXGI_FORMAT_R24G8_TYPELESS",
                                                     bind_flags="D3D11_BIND_SHADER_RESOURCE|D3D11_BIND_DEPTH_STENCIL"))
    gb.depth_srv = device.create_shader_resource_view(gb.depth, ShaderResourceViewDesc(
        format="DXGI_FORMAT_R24_UNORM_X8_TYPELESS", view_dimension="D3D11_SRV_DIMENSION_TEXTURE2D",
        most_detailed_mip=0, mip_levels=1))
    gb.depth_stencil = device.create_depth_stencil_view(gb.depth, DepthStencilViewDesc(
        format="DXGI_FORMAT_D24_UNORM_S8_UINT", view_dimension="D3D11_DSV_DIMENSION_TEXTURE2D"))
    gb.constants["time0"] = (time * 60.0, 0.0, 0.0, 0.0)
    gb.constants["vpmatrix"] = xm.XMStoreFloat4x4(gb.view_proj)
    gb.constants["view_pos"] = (*camera.eye, 1.0)
    gb.cbuffer0 = gb.constant_buffer(CBUFFER0)
    return gb


def draw(lesson, gb: GBuffer, items: list[Item]) -> GBuffer:
    """4.1: the G-buffer pass - OMSetRenderTargets(3, targets, depth), clear everything, every
    object once with its world matrix, material (b1) and albedo texture (t0)."""
    device, context = gb.device, gb.context
    vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("app2_vs_phong"), profile="vs_5_0"))
    layout = device.create_input_layout(ELEMENTS, vs)
    # the G-buffer pixel shader as lesson 4.1 assembles it around Sect. 4.1's fragment (its variants.json)
    ps = device.create_pixel_shader(tutorial.lesson("4.1").compile_variant("ch4_01_ps_gbuffer_output.lesson.hlsl",
                                                                           profile="ps_5_0"))

    # 2.9 / 3.6: the textures - the stone of Fig. 3.20 for the floor, a plain texture of the
    # material's albedo for the other objects - and the linear/wrap sampler in s0
    def albedo_texture(m: assets.Material):
        if m.name == "stone floor":
            return device.create_shader_resource_view(
                Texture.from_image(assets.stone(256), format="DXGI_FORMAT_R8G8B8A8_UNORM", mips=0))
        texels = np.tile(np.array((*m.albedo, 1.0), np.float32), (4, 4, 1))
        return device.create_shader_resource_view(Texture.from_image(texels, format="DXGI_FORMAT_R8G8B8A8_UNORM"))

    textures = [albedo_texture(m) for m in assets.MATERIALS]
    sampler = device.create_sampler_state(SamplerDesc(
        filter="D3D11_FILTER_MIN_MAG_MIP_LINEAR", address_u="D3D11_TEXTURE_ADDRESS_WRAP",
        address_v="D3D11_TEXTURE_ADDRESS_WRAP", address_w="D3D11_TEXTURE_ADDRESS_WRAP", mip_lod_bias=0.0,
        max_anisotropy=1, comparison_func="D3D11_COMPARISON_ALWAYS", border_color=(0.0, 0.0, 0.0, 0.0),
        min_lod=0.0, max_lod=FLT_MAX))
    material_buffer = gb.constant_buffer(MATERIAL)

    # 2.4 / 2.10: no culling, the depth test on
    context.rs_set_state(device.create_rasterizer_state(RasterizerDesc(
        fill_mode="D3D11_FILL_SOLID", cull_mode="D3D11_CULL_NONE", front_counter_clockwise=False,
        depth_bias=0, depth_bias_clamp=0.0, slope_scaled_depth_bias=0.0, depth_clip_enable=True,
        scissor_enable=False, multisample_enable=False, antialiased_line_enable=False)))
    context.om_set_depth_stencil_state(device.create_depth_stencil_state(DepthStencilDesc(depth_enable=True)), 0)
    context.rs_set_viewports([Viewport(0, 0, gb.width, gb.height, 0.0, 1.0)])

    targets = (gb.diffuse.rtv, gb.normal.rtv, gb.specular.rtv)
    context.om_set_render_targets(list(targets), gb.depth_stencil)
    for rtv in targets:
        context.clear_render_target_view(rtv, (0.0, 0.0, 0.0, 0.0))
    context.clear_depth_stencil_view(gb.depth_stencil, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
    context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
    context.ia_set_input_layout(layout)
    context.vs_set_shader(vs)
    context.vs_set_constant_buffers(0, 1, [gb.cbuffer0])
    context.ps_set_shader(ps)
    context.ps_set_constant_buffers(1, 1, [material_buffer])
    context.ps_set_samplers(0, 1, [sampler])

    def set_item(item: Item) -> None:
        gb.constants["wmatrix"] = xm.XMStoreFloat4x4(item.world)
        gb.update(gb.cbuffer0, gb.constants)
        m = assets.MATERIALS[item.material]
        material = np.zeros((), MATERIAL)
        material["mat_specular"] = (*m.f0, 0.0)
        material["mat_params"] = (m.roughness, m.metalness, item.material / 1023.0, 0.0)
        gb.update(material_buffer, material)
        context.ps_set_shader_resources(0, 1, [textures[item.material]])

    gb.draw_items(items, set_item)
    return gb


def render(lesson, width: int, height: int, scene=chapter_scene, *, time: float = 0.0) -> tuple[GBuffer, list[Item]]:
    """A new device with ``scene()``'s objects drawn into the G-buffer."""
    items, camera = scene()
    gb = create(width, height, camera, time=time)
    return draw(lesson, gb, items), items
