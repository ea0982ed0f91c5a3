"""Section 3.4, Fresnel part: the Cook-Torrance specular reflection alone (Fig. 3.8) on the
sphere of Example9, for roughness 0.2 ... 1 (columns) and F0 = 0.04, 0.4 and the gold
(1.0, 0.86, 0.56) (rows).

Every sphere is one frame of Example9 (the chapter's ``example9.py``: the book's C++ set-up in
snake_case) drawn into its own square viewport of the back buffer, the figure's panels in a
grid.  Appendix 3 hard-codes its material, so the pixel shader is
``app3_ps_cook_torrance.lesson.hlsl`` (``variants.json`` next to this file: the listing plus recorded edits): the listing with a black albedo, no
ambient, and ``F0_0`` and ``roughness`` shader constants (globals, in the constant buffer
``$Globals`` that the C++ fills per sphere).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROUGHNESS = (0.2, 0.4, 0.6, 0.8, 1.0)
FRESNEL0 = ((0.04, 0.04, 0.04), (0.4, 0.4, 0.4), (1.0, 0.86, 0.56))
# the pixel shader's $Globals: float3 F0_0; float roughness; - one XMFLOAT4, 16 bytes
GLOBALS = np.dtype([("F0_0", "<f4", 3), ("roughness", "<f4")])


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    example9 = lesson.helper("example9")
    frame = example9.create(lesson, width, height, time=time)
    device, context = frame.device, frame.context
    # one square viewport per panel: a row per F0, a column per roughness, centred in the window
    panels = example9.panel_grid(width, height, len(ROUGHNESS), len(FRESNEL0))

    # App. 3 with its material as shader constants, the texture in t0, the sampler in s0 and the
    # pixel shader's constant buffer $Globals (b0) with the sphere's F0 and roughness
    ps = device.create_pixel_shader(lesson.compile_variant("app3_ps_cook_torrance.lesson.hlsl", profile="ps_5_0"))
    context.ps_set_shader_resources(0, 1, [frame.white_texture()])
    context.ps_set_samplers(0, 1, [frame.linear_sampler()])
    context.ps_set_shader(ps)
    globals_buffer = frame.constant_buffer(GLOBALS)
    context.ps_set_constant_buffers(0, 1, [globals_buffer])

    # the frame: one DrawIndexed(4800, 0, 0) per panel
    def material(f0, r: float) -> np.ndarray:
        m = np.zeros((), GLOBALS)
        m["F0_0"], m["roughness"] = f0, r
        return m

    frame.clear()
    return {"specular": frame.draw_panels(globals_buffer, [
        (panel, material(f0, r)) for row, f0 in zip(panels, FRESNEL0, strict=True)
        for panel, r in zip(row, ROUGHNESS, strict=True)])}
