"""Section 3.4, first part: Smith's G (Fig. 3.6) and the GGX distribution D (Fig. 3.7) on the
sphere of Example9, lit from the left, for roughness 0.2, 0.4, 0.6, 0.8 and 1.

Every sphere is one frame of Example9 (the chapter's ``example9.py``: the book's C++ set-up in
snake_case) drawn into its own square viewport of the back buffer, the figure's panels side by
side; the light is moved to the sphere's left as the text says.  Appendix 3 hard-codes ``roughness = 0.3`` and returns the full
colour, so the pixel shader is ``app3_ps_cook_torrance.lesson.hlsl`` (``variants.json`` next to this file: the listing plus recorded edits): the
listing with ``roughness`` a shader constant (a global, in the constant buffer ``$Globals``
that the C++ fills per sphere) and the macro SHOW for the colour, compiled twice with
``defines`` (D3DCompileFromFile's pDefines): SHOW = G and SHOW = D.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROUGHNESS = (0.2, 0.4, 0.6, 0.8, 1.0)
# the pixel shader's $Globals: float roughness, padded to one XMFLOAT4 (16 bytes)
GLOBALS = np.dtype([("roughness", "<f4"), ("padding", "<f4", 3)])


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    example9 = lesson.helper("example9")
    # 3.4, Figs. 3.6-3.7: "the sphere lit by a light source to the left of it" - the point light
    # moved from Example9's (1.8, 1.8, 3.0) to world +x (the screen's left for this camera), far
    # enough for the light to arrive almost parallel: the left half of the sphere is lit
    frame = example9.create(lesson, width, height, time=time, light_pos=(10.0, 0.0, 0.0))
    device, context = frame.device, frame.context
    # one square viewport per panel, a row of five in the middle of the window
    (panels,) = example9.panel_grid(width, height, len(ROUGHNESS))

    # App. 3: the pixel shader, compiled with SHOW = G (Fig. 3.6) and with SHOW = D (Fig. 3.7)
    pixel_shaders = {show: device.create_pixel_shader(lesson.compile_variant(
                         "app3_ps_cook_torrance.lesson.hlsl", profile="ps_5_0", defines={"SHOW": show}))
                     for show in ("G", "D")}
    # App. 3: Texture t0 and the sampler in s0; the pixel shader's constant buffer $Globals (b0)
    # with the sphere's roughness
    context.ps_set_shader_resources(0, 1, [frame.white_texture()])
    context.ps_set_samplers(0, 1, [frame.linear_sampler()])
    globals_buffer = frame.constant_buffer(GLOBALS)
    context.ps_set_constant_buffers(0, 1, [globals_buffer])

    # the frames: one picture per figure, one DrawIndexed(4800, 0, 0) per panel
    def material(r: float) -> np.ndarray:
        m = np.zeros((), GLOBALS)
        m["roughness"] = r
        return m

    pictures = {}
    for name, show in (("ggx_g", "G"), ("ggx_d", "D")):
        frame.clear()
        context.ps_set_shader(pixel_shaders[show])
        pictures[name] = frame.draw_panels(globals_buffer, [(panel, material(r))
                                                            for panel, r in zip(panels, ROUGHNESS, strict=True)])
    return pictures
