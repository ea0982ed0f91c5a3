"""Section 3.7: environment mapping with a cube texture - spheres of roughness 0.3 to 0.6, each
with its own albedo, reflecting the cube map around them (Fig. 3.17).

Every sphere is one frame of Example9 (lesson 3.4d; the chapter's ``example9.py``: the C++
set-up in snake_case) drawn into its own square viewport of the back buffer.  The pixel shader
is ``ch3_07_ps_envmap.lesson.hlsl`` (``variants.json`` next to this file): Appendix 3 with the fragment's cube-map lookup multiplying the albedo, the material
in the shader constants of ``$Globals``.  The cube map is ``hlslpy.assets.cube_environment``:
a blue sky with a sun, a hazy horizon and a checkered ground (the book shows its cube map,
Figs. 3.15-3.16, but the file is not part of it).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hlslpy import assets
from hlslpy.pipeline.resources import SubresourceData, Texture2DDesc

HERE = Path(__file__).resolve().parent
# (albedo_0, roughness) of the objects, left to right: silver, gold, Appendix 3's warm albedo, blue
OBJECTS = (((0.95, 0.95, 0.95), 0.3), ((1.0, 0.86, 0.56), 0.4), ((0.6, 0.48, 0.36), 0.5),
           ((0.56, 0.75, 0.95), 0.6))
# the pixel shader's $Globals: float3 material_albedo; float material_roughness; (16 bytes)
GLOBALS = np.dtype([("material_albedo", "<f4", 3), ("material_roughness", "<f4")])


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    example9 = lesson.helper("example9")
    frame = example9.create(lesson, width, height, time=time)
    device, context = frame.device, frame.context
    # one square viewport per object, a row in the middle of the window
    (panels,) = example9.panel_grid(width, height, len(OBJECTS))
    # App. 3 with the environment-map fragment
    ps = device.create_pixel_shader(lesson.compile_variant("ch3_07_ps_envmap.lesson.hlsl", profile="ps_5_0"))

    # 3.7: the cube texture - six square faces +X, -X, +Y, -Y, +Z, -Z in one texture of ArraySize 6
    # with MiscFlags D3D11_RESOURCE_MISC_TEXTURECUBE (what LoadFromDDSFile makes of a cube DDS);
    # its shader resource view has the dimension D3D11_SRV_DIMENSION_TEXTURECUBE
    faces = assets.cube_environment(128)
    cube = device.create_texture2d(
        Texture2DDesc(128, 128, 1, 6, "DXGI_FORMAT_R8G8B8A8_UNORM", usage="D3D11_USAGE_DEFAULT",
                      bind_flags="D3D11_BIND_SHADER_RESOURCE", misc_flags="D3D11_RESOURCE_MISC_TEXTURECUBE"),
        [SubresourceData(assets.texel_bytes(face), 128 * 4, 0) for face in faces])
    cubemap = device.create_shader_resource_view(cube)
    # the pixel shader, its $Globals (b0), the cube in t0 and the linear sampler in s0 (2.9; for
    # a cube the address mode does not matter)
    context.ps_set_shader(ps)
    globals_buffer = frame.constant_buffer(GLOBALS)
    context.ps_set_constant_buffers(0, 1, [globals_buffer])
    context.ps_set_shader_resources(0, 1, [cubemap])
    context.ps_set_samplers(0, 1, [frame.linear_sampler()])

    def material(albedo, roughness: float) -> np.ndarray:
        m = np.zeros((), GLOBALS)
        m["material_albedo"], m["material_roughness"] = albedo, roughness
        return m

    frame.clear()
    return {"environment": frame.draw_panels(globals_buffer, [
        (panel, material(albedo, roughness)) for panel, (albedo, roughness) in zip(panels, OBJECTS, strict=True)])}
