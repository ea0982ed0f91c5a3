"""Section 4.1: the G-buffer, Fig. 4.1.

The chapter-4 scene (``hlslpy.assets.scene_objects``) is drawn once with Appendix 2's vertex
shader and the G-buffer pixel shader of Sect. 4.1 (``ch4_01_ps_gbuffer_output.lesson.hlsl``, ``variants.json``)
into three render targets at once - diffuse + roughness, normal + material index, specular +
metalness - and the depth buffer of Appendix 1 that is also a shader resource; the pass itself is
``gbuffer.py`` in the chapter folder, shared by the chapter's lessons (the book's C++ calls in
snake_case).  Pictures (Fig. 4.1, a-f): ``albedo``, ``normals`` (n*0.5 + 0.5 as colour),
``specular``, ``depth``, ``materials`` (the material index read back from the normal target's
alpha, index/4 as grey) and ``lit`` - the scene after applying all lights, computed from the
G-buffer alone by the light volumes of lesson 4.2.
"""

from __future__ import annotations

import numpy as np

from hlslpy.tutorial import rgba8


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    gbuffer = lesson.helper("gbuffer")
    gb, _items = gbuffer.render(lesson, width, height, gbuffer.chapter_scene, time=time)

    # Fig. 4.1: the surfaces as pictures (what a debug view of the G-buffer would show)
    normal = gb.normal.texture.to_numpy()                          # float RGBA: n and index/1023
    background = normal[..., :3].any(axis=-1, keepdims=True)
    shown_normal = np.where(background, normal[..., :3] * 0.5 + 0.5, 0.0)
    index = np.where(background[..., 0], np.rint(normal[..., 3] * 1023.0), 0.0)

    def picture(rgb: np.ndarray) -> np.ndarray:
        grey = rgb if rgb.ndim == 3 else np.repeat(rgb[..., None], 3, axis=-1)
        out = np.full(grey.shape[:2] + (4,), 255, np.uint8)
        out[..., :3] = np.clip(grey * 255.0 + 0.5, 0, 255).astype(np.uint8)
        return out

    pictures = {"albedo": rgba8(gb.diffuse.texture), "normals": picture(shown_normal),
                "specular": rgba8(gb.specular.texture), "depth": picture(rgba8(gb.depth_srv)[..., 0] / 255.0),
                "materials": picture(index / 4.0)}

    # Fig. 4.1 f: the 3D scene after applying all lights - lesson 4.2's point lights, each read
    # from the G-buffer through its light volume, summed with ONE + ONE
    lights = lesson.helper("light_volumes")
    point_lights = lights.point_light_buffers(lights.point_lights(), gb.camera.eye)
    pictures.update(lights.draw(lesson, gb, {"lit": (lights.point_light_shader(), point_lights)}))
    return pictures
