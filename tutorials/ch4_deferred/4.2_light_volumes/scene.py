"""Section 4.2: deferred point lights with stencil light volumes, Figs. 4.2-4.5.

The G-buffer pass of lesson 4.1 over the chapter-4 scene (``gbuffer.py`` in the chapter folder),
then, for each of 32 coloured point lights, the three stencil passes of Sect. 4.2 over its light
volume (``light_volumes.py``) with the lighting shader of this lesson: ``variants.json`` builds
it from Appendix 4 (the position from the depth), Sect. 3.5 (the attenuation, exactly 0 at the
sphere's radius) and the lighting model of Sect. 3.4 - Appendix 3's Cook-Torrance terms, with the
material from the G-buffer - summed by ONE + ONE blending into an sRGB back buffer.

Pictures: ``lit`` - the scene lit by the sum of the lights, each reaching only the surfaces
inside its sphere, no shadows (Figs. 4.4-4.5); ``albedo`` - the G-buffer's colours, to compare.
"""

from __future__ import annotations

import numpy as np

from hlslpy.tutorial import rgba8


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    gbuffer, lights = lesson.helper("gbuffer"), lesson.helper("light_volumes")
    gb, _items = gbuffer.render(lesson, width, height, gbuffer.chapter_scene, time=time)
    # the book gives no scene values: 32 coloured lights just above the floor (light_volumes.point_lights)
    point_lights = lights.point_light_buffers(lights.point_lights(), gb.camera.eye)
    out = lights.draw(lesson, gb, {"lit": (lights.point_light_shader(), point_lights)})
    out["albedo"] = rgba8(gb.diffuse.texture)
    return out
