"""Section 3.4, last part: roughness and metalness read from textures (Fig. 3.12) on the
sphere of Example9 - Appendix 3's pixel shader with the lines of ch3_04_ps_material_textures.

The frame is Example9's (the chapter's ``example9.py``: the book's C++ set-up in the book's
order, the C++ method names in snake_case) in the window's centred square viewport.  The pixel
shader is ``ch3_04_ps_material_textures.lesson.hlsl`` (``variants.json`` next to this file) (the fragment put into
Appendix 3).  Two pictures, one per variant of the fragment: ``two_textures`` - roughness in t1
and metalness in t2, one channel each - and ``one_texture`` - metalness and roughness in the red
and green of one texture in t1, DXGI_FORMAT_R8G8_UNORM (the book's R8G8_UINT cannot be
sampled).  The maps are the same, so are the pictures.  The author's textures are not in the
book: ``example9.wood_texture`` stands in for wood2.dds and ``material_maps`` makes the material maps.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hlslpy.pipeline.resources import Texture

HERE = Path(__file__).resolve().parent


def material_maps(size: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """(roughness, metalness) as 8-bit one-channel maps: metal squares on a checkerboard of
    16 x 8 cells (Km 1 or 0), and a roughness that alternates between rough 0.6 and glossy 0.15
    in eight bands running down the texture (around the sphere; the highlight of Example9's light
    falls into a glossy one)."""
    v, u = np.meshgrid((np.arange(size) + 0.5) / size, (np.arange(size) + 0.5) / size, indexing="ij")
    metalness = (np.floor(u * 16) + np.floor(v * 8)) % 2
    roughness = np.where(np.floor(u * 8) % 2 == 1, 0.15, 0.6)
    return (roughness * 255 + 0.5).astype(np.uint8), (metalness * 255 + 0.5).astype(np.uint8)


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    example9 = lesson.helper("example9")
    frame = example9.create(lesson, width, height, time=time)
    device, context = frame.device, frame.context
    # the viewport: the window's centred square, because the projection's AspectRatio is 1.0f
    # as the book prints it
    ((square,),) = example9.panel_grid(width, height, 1)

    # 3.4: Appendix 3 with the fragment's lines, compiled for each of its two variants
    source = "ch3_04_ps_material_textures.lesson.hlsl"
    ps_two = device.create_pixel_shader(lesson.compile_variant(source, profile="ps_5_0"))
    ps_one = device.create_pixel_shader(lesson.compile_variant(source, profile="ps_5_0", defines={"ONE_TEXTURE": "1"}))

    # 2.9 / App. 3: the colour texture in t0 (LoadFromDDSFile("wood2.dds") + CreateShaderResourceView,
    # with its mip chain) and the sampler of Sect. 2.9 in s0: MIN_MAG_MIP_LINEAR, WRAP
    texture = Texture.from_image(example9.wood_texture(), format="DXGI_FORMAT_R8G8B8A8_UNORM", mips=0)
    context.ps_set_shader_resources(0, 1, [device.create_shader_resource_view(texture)])
    context.ps_set_samplers(0, 1, [frame.linear_sampler()])
    # 3.4: the material textures - roughness and metallic, one channel each (R8_UNORM) ...
    roughness_map, metalness_map = material_maps()
    roughness = device.create_shader_resource_view(
        Texture.from_image(roughness_map, format="DXGI_FORMAT_R8_UNORM", mips=0))
    metallic = device.create_shader_resource_view(
        Texture.from_image(metalness_map, format="DXGI_FORMAT_R8_UNORM", mips=0))
    # ... and the single two-channel texture, r = metalness, g = roughness (R8G8_UNORM)
    both = np.stack([metalness_map, roughness_map, np.zeros_like(roughness_map)], axis=-1)
    metallic_roughness = device.create_shader_resource_view(
        Texture.from_image(both, format="DXGI_FORMAT_R8G8_UNORM", mips=0))

    # the frames: clear, bind, DrawIndexed(4800, 0, 0), once per variant
    pictures = {}
    # deviceContext->PSSetShaderResources(1, 1, &roughness); PSSetShaderResources(2, 1, &metallic);
    frame.clear()
    context.ps_set_shader(ps_two)
    context.ps_set_shader_resources(1, 1, [roughness])
    context.ps_set_shader_resources(2, 1, [metallic])
    pictures["two_textures"] = frame.draw_panels(None, [(square, None)])
    # the variant: the one two-channel texture in slot 1, slot 2 emptied
    frame.clear()
    context.ps_set_shader(ps_one)
    context.ps_set_shader_resources(1, 2, [metallic_roughness, None])
    pictures["one_texture"] = frame.draw_panels(None, [(square, None)])
    return pictures
