"""Section 4.3, end: the SSAO parameters, Fig. 4.12, a-f.

The G-buffer pass of lesson 4.1 over lesson 4.3's corridor (the chapter's ``gbuffer.py``), then
the SSAO pass of lesson 4.3 (``ssao.py``) once per panel of Fig. 4.12 with the panel's four ssao
values - radius, cone threshold, distance scale, intensity - in cbuffer Null (lesson 4.3's
variant of Appendix 6, the place of the book's per-material ``mat.ssao``).  Panel a, the scene
without AO, is the corridor lit by point lights through the light volumes of lesson 4.2
(``light_volumes.py``).
"""

from __future__ import annotations

import numpy as np

# Fig. 4.12, b-f, as the book prints them (d repeats b's values)
PANELS = {"b_ssao_0.075_0_5_3": (0.075, 0.0, 5.0, 3.0), "c_ssao_0.05_0_5_1": (0.05, 0.0, 5.0, 1.0),
          "d_ssao_0.075_0_5_3": (0.075, 0.0, 5.0, 3.0), "e_ssao_0.075_0.25_5_3": (0.075, 0.25, 5.0, 3.0),
          "f_ssao_0.075_0_50_3": (0.075, 0.0, 50.0, 3.0)}
# the book gives no lights for the scene: pale lights along the corridor, up to the far wall
CORRIDOR_LIGHTS = {"count": 24, "spread": ((-2.4, 2.4), (0.6, 2.6), (1.5, 19.0)), "seed": 3, "power": 5.0,
                   "white": 0.75, "radii": (2.5, 4.0)}


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    gbuffer, ssao, volumes = lesson.helper("gbuffer"), lesson.helper("ssao"), lesson.helper("light_volumes")
    gb, _items = gbuffer.render(lesson, width, height, gbuffer.corridor_scene, time=time)
    lights = volumes.point_light_buffers(volumes.point_lights(**CORRIDOR_LIGHTS), gb.camera.eye)
    pictures = volumes.draw(lesson, gb, {"a_without_ao": (volumes.point_light_shader(), lights)})
    shader = ssao.parameter_shader()
    distinct = list(dict.fromkeys(PANELS.values()))                # d is b again: drawn once
    drawn = dict(zip(distinct, ssao.draw(lesson, gb, [(shader, p) for p in distinct]), strict=True))
    pictures.update({name: drawn[params] for name, params in PANELS.items()})
    return pictures
