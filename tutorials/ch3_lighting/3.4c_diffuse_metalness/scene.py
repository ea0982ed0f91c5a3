"""Section 3.4, diffuse and metalness part: Lambert diffuse plus Cook-Torrance specular on the
sphere of Example9 - Fig. 3.9, the spheres of Fig. 3.8 (F0 = 0.04, 0.4, (1.0, 0.86, 0.56) by
row, roughness 0.2 ... 1 by column) with the albedos (0, 0.2, 0.7), (1, 0.1, 0) and
(0.04, 0.04, 0.04), one per row, and Fig. 3.10, metalness Km = 0, 0.5 and 1.

Every sphere is one frame of Example9 (the chapter's ``example9.py``: the book's C++ set-up in
snake_case) drawn into its own square viewport of the back buffer, the
figure's panels side by side.  Appendix 3 hard-codes its material, so the pixel shader is
``app3_ps_cook_torrance.lesson.hlsl`` (``variants.json`` next to this file: the listing plus recorded edits): the listing without the ambient term
and with ``albedo_0``, ``Km``, ``F0_0`` and ``roughness`` shader constants (globals, in the
constant buffer ``$Globals`` that the C++ fills per sphere).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROUGHNESS = (0.2, 0.4, 0.6, 0.8, 1.0)
# Fig. 3.9: "the spheres as in Fig. 3.8, but with the diffuse part" - its F0 rows, with an albedo each
ROWS = (((0.0, 0.2, 0.7), (0.04, 0.04, 0.04)),      # (albedo_0, F0_0): blue dielectric
        ((1.0, 0.1, 0.0), (0.4, 0.4, 0.4)),         # red
        ((0.04, 0.04, 0.04), (1.0, 0.86, 0.56)))    # near-black albedo, gold F0
# Fig. 3.10: Appendix 3's own material (albedo_0 (0.6, 0.48, 0.36), F0_0 0.04, roughness 0.3)
METALNESS = (0.0, 0.5, 1.0)

# the pixel shader's $Globals: float3 albedo_0; float Km; float3 F0_0; float roughness; (32 bytes)
GLOBALS = np.dtype([("albedo_0", "<f4", 3), ("Km", "<f4"), ("F0_0", "<f4", 3), ("roughness", "<f4")])


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    example9 = lesson.helper("example9")
    frame = example9.create(lesson, width, height, time=time)
    device, context = frame.device, frame.context
    # square viewports: Fig. 3.9 a row per material, a column per roughness; Fig. 3.10 one row
    panels = example9.panel_grid(width, height, len(ROUGHNESS), len(ROWS))
    (panels_km,) = example9.panel_grid(width, height, len(METALNESS))

    # App. 3 with its material as shader constants, the texture in t0, the sampler in s0 and the
    # pixel shader's constant buffer $Globals (b0) with the sphere's material
    ps = device.create_pixel_shader(lesson.compile_variant("app3_ps_cook_torrance.lesson.hlsl", profile="ps_5_0"))
    context.ps_set_shader_resources(0, 1, [frame.white_texture()])
    context.ps_set_samplers(0, 1, [frame.linear_sampler()])
    context.ps_set_shader(ps)
    globals_buffer = frame.constant_buffer(GLOBALS)
    context.ps_set_constant_buffers(0, 1, [globals_buffer])

    def material(albedo_0, km: float, f0_0, roughness: float) -> np.ndarray:
        m = np.zeros((), GLOBALS)
        m["albedo_0"], m["Km"], m["F0_0"], m["roughness"] = albedo_0, km, f0_0, roughness
        return m

    # the frames: one picture per figure, one DrawIndexed(4800, 0, 0) per panel
    pictures = {}
    frame.clear()
    pictures["albedo"] = frame.draw_panels(globals_buffer, [
        (panel, material(albedo_0, 0.0, f0_0, r)) for row, (albedo_0, f0_0) in zip(panels, ROWS, strict=True)
        for panel, r in zip(row, ROUGHNESS, strict=True)])
    frame.clear()
    pictures["metalness"] = frame.draw_panels(globals_buffer, [
        (panel, material((0.6, 0.48, 0.36), km, (0.04, 0.04, 0.04), 0.3))
        for panel, km in zip(panels_km, METALNESS, strict=True)])
    return pictures
