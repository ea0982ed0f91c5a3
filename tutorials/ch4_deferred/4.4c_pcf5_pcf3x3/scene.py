"""Section 4.4 with Appendix 8: soft shadow edges with PCF-5 and PCF 3x3, Figs. 4.20-4.21.

The passes are those of lesson 4.4b (its ``scene.py``: the shadow cube of
Appendix 7, the G-buffer of lesson 4.1, the point light's lighting pass with the comparison
sampler COMPARISON_MIN_MAG_MIP_LINEAR / CLAMP / LESS in s2 and the cube in t6), with cube faces
of 512 x 512 - the ``shadow_resolution`` the corrected copies declare.  The lighting pass runs
once with each filter, lesson 4.4b's lighting shader with Appendix 8's filter included
(``variants.json``): ``pcf5`` (five comparisons on a disc of radius 2.5 texels) and ``pcf3x3``
(nine comparisons one texel apart), side by side.
"""

from __future__ import annotations

import numpy as np

from hlslpy import tutorial

SHADOW_RESOLUTION = 512                    # = shadow_resolution of app8_ps_pcf5/pcf3x3.fixed.hlsl
LINEAR = "D3D11_FILTER_COMPARISON_MIN_MAG_MIP_LINEAR"


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    passes = tutorial.lesson("4.4b").scene_module()
    return passes.render_room(lesson, width, height, {
        "pcf5": (lesson.compile_variant("app8_ps_pcf5.lesson.hlsl", profile="ps_5_0"), LINEAR),
        "pcf3x3": (lesson.compile_variant("app8_ps_pcf3x3.lesson.hlsl", profile="ps_5_0"), LINEAR),
    }, shadow_resolution=SHADOW_RESOLUTION)
