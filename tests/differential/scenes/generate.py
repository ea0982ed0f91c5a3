"""Writes the scene files whose numbers are computed (matrices, a sphere mesh):
texture_mips_floor.json, lit_sphere.json, cube_target.json and shadow_pcf.json.  Run it from anywhere; the files are committed, so
this only matters when changing those scenes."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent


def look_at_lh(eye, at, up) -> np.ndarray:
    """XMMatrixLookAtLH (row-vector convention)."""
    eye, at, up = (np.asarray(v, np.float64) for v in (eye, at, up))
    z = (at - eye) / np.linalg.norm(at - eye)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.identity(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = x, y, z
    m[3, :3] = [-x @ eye, -y @ eye, -z @ eye]
    return m


def perspective_fov_lh(fov_y: float, aspect: float, near: float, far: float) -> np.ndarray:
    """XMMatrixPerspectiveFovLH."""
    h = 1.0 / math.tan(fov_y / 2)
    q = far / (far - near)
    return np.array([[h / aspect, 0, 0, 0], [0, h, 0, 0], [0, 0, q, 1], [0, 0, -q * near, 0]])


def rows(m: np.ndarray) -> list[list[float]]:
    return [[round(float(v), 6) for v in r] for r in m]


def dump(path: Path, scene: dict, bulk: dict[str, list]) -> None:
    """JSON with the bulky lists one item per line."""
    head = json.dumps(scene, indent=2)[:-2]
    parts = []
    for key, items in bulk.items():
        if key == "indices":
            lines = [", ".join(str(i) for i in items[k:k + 24]) for k in range(0, len(items), 24)]
            parts.append(f'  "{key}": [\n    ' + ",\n    ".join(lines) + "\n  ]")
        else:
            parts.append(f'  "{key}": [\n' + ",\n".join("    " + json.dumps(v) for v in items)
                         + "\n  ]")
    path.write_text(head + ",\n" + ",\n".join(parts) + "\n}\n")


def floor() -> None:
    w, h = 128, 96
    view = look_at_lh([0, 1.0, -1.0], [0, 0, 6], [0, 1, 0])
    proj = perspective_fov_lh(math.radians(60), w / h, 0.1, 100)
    verts = [{"POSITION": [-6, 0, 0], "TEXCOORD": [0, 0]},
             {"POSITION": [6, 0, 0], "TEXCOORD": [1, 0]},
             {"POSITION": [6, 0, 40], "TEXCOORD": [1, 1]},
             {"POSITION": [-6, 0, 40], "TEXCOORD": [0, 1]}]
    scene = {
        "description": "A checker floor receding to the horizon (perspective, 60 degree field of "
                       "view): 64x64 checker with its full mip chain, trilinear filtering, wrap "
                       "addressing, repeated 6x20 times. Near the camera the cells are sharp, "
                       "toward the horizon the mips blend them to grey; above the horizon is "
                       "the clear colour.",
        "render_target": {"width": w, "height": h},
        "clear_color": [0.3, 0.5, 0.8, 1.0],
        "depth_buffer": True,
        "shaders": {"vs": {"file": "../shaders/textured_mvp.hlsl", "entry": "VSMain"},
                    "ps": {"file": "../shaders/textured_mvp.hlsl", "entry": "PSMain"}},
        "cbuffers": {"b0": [{"matrix": rows(view @ proj)}, [6, 20]]},
        "textures": {"t0": {"pattern": "checker", "size": [64, 64], "cell": 8, "mip_levels": 0}},
        "samplers": {"s0": {"filter": "linear", "address": "wrap"}},
        "input_layout": [{"semantic": "POSITION", "format": "R32G32B32_FLOAT"},
                         {"semantic": "TEXCOORD", "format": "R32G32_FLOAT"}],
        "rasterizer": {"cull": "none"},
        "indices": [0, 3, 2, 0, 2, 1],
    }
    dump(HERE / "texture_mips_floor.json", scene, {"vertices": verts})


def sphere() -> None:
    w, h = 96, 96
    eye = np.array([0.0, 0.0, -3.0])
    view = look_at_lh(eye, [0, 0, 0], [0, 1, 0])
    proj = perspective_fov_lh(math.radians(50), w / h, 0.5, 10)
    stacks, slices = 16, 24
    verts, idx = [], []
    for i in range(stacks + 1):
        theta = math.pi * i / stacks                       # 0 at the top (+y)
        for j in range(slices + 1):
            phi = 2 * math.pi * j / slices
            n = [math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi)]
            n = [round(c, 6) + 0.0 for c in n]
            verts.append({"POSITION": n, "NORMAL": n, "COLOR": [1, 1, 1, 1],
                          "TEXCOORD": [round(j / slices, 6), round(i / stacks, 6)]})
    for i in range(stacks):
        for j in range(slices):
            a, b = i * (slices + 1) + j, (i + 1) * (slices + 1) + j
            # clockwise seen from outside (D3D11 front faces)
            idx += [a, a + 1, b, a + 1, b + 1, b]
    # app2_vs_phong.hlsl multiplies mul(matrix, vector): it wants the transposes of the
    # row-vector DirectXMath matrices (written here as HLSL indexes them).
    vp = (view @ proj).T
    scene = {
        "description": "The book's Blinn-Phong shaders (Appendix 2, app2_vs_phong.hlsl / "
                       "app2_ps_phong.hlsl) on a unit sphere (16x24 segments, indexed, "
                       "back faces culled) lit by a point light up and to the left of the "
                       "camera; D24_UNORM_S8_UINT depth.",
        "render_target": {"width": w, "height": h},
        "clear_color": [0.05, 0.05, 0.08, 1.0],
        "depth_buffer": {"format": "D24_UNORM_S8_UINT", "clear": 1.0},
        "shaders": {
            "vs": {"file": "../../../tutorials/book/listings/app2_vs_phong.hlsl"},
            "ps": {"file": "../../../tutorials/book/listings/app2_ps_phong.hlsl"}},
        "cbuffers": {"b0": [
            [0, 0, 0, 0],
            {"matrix": rows(vp)},
            {"matrix": rows(np.identity(4))},
            [1, 1, 1, 1],
            [-2, 2.5, -3, 1],
            [0, 0, 1, 0],
            [0, 0, 0, 0],
            [float(eye[0]), float(eye[1]), float(eye[2]), 1]]},
        "input_layout": [{"semantic": "POSITION", "format": "R32G32B32_FLOAT"},
                         {"semantic": "NORMAL", "format": "R32G32B32_FLOAT"},
                         {"semantic": "COLOR", "format": "R8G8B8A8_UNORM"},
                         {"semantic": "TEXCOORD", "format": "R32G32_FLOAT"}],
    }
    dump(HERE / "lit_sphere.json", scene, {"vertices": verts, "indices": idx})


def orthographic_lh(w: float, h: float, near: float, far: float) -> np.ndarray:
    """XMMatrixOrthographicLH."""
    q = 1.0 / (far - near)
    return np.array([[2 / w, 0, 0, 0], [0, 2 / h, 0, 0], [0, 0, q, 0], [0, 0, -q * near, 1]])


def cube_faces() -> list[np.ndarray]:
    """The six view-projections of a cube map at the origin, D3D11's face order and up vectors
    (+X, -X, +Y, -Y, +Z, -Z), 90 degree field of view."""
    at = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))
    up = ((0, 1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1), (0, 1, 0), (0, 1, 0))
    proj = perspective_fov_lh(math.pi / 2, 1.0, 0.1, 10.0)
    return [look_at_lh([0, 0, 0], a, u) @ proj for a, u in zip(at, up, strict=True)]


def cube_target() -> None:
    size = 32
    # an octahedron around the origin, one colour per corner, seen from inside
    corners = {"+x": [2, 0, 0], "-x": [-2, 0, 0], "+y": [0, 2, 0], "-y": [0, -2, 0],
               "+z": [0, 0, 2], "-z": [0, 0, -2]}
    colors = {"+x": [1, 0.2, 0.2, 1], "-x": [0.2, 1, 1, 1], "+y": [0.2, 1, 0.2, 1],
              "-y": [1, 0.2, 1, 1], "+z": [0.2, 0.3, 1, 1], "-z": [1, 1, 0.2, 1]}
    verts = []
    for sx in ("+x", "-x"):
        for sy in ("+y", "-y"):
            for sz in ("+z", "-z"):
                verts += [{"POSITION": corners[k], "COLOR": colors[k]} for k in (sx, sy, sz)]
    scene = {
        "description": "Layered rendering into a cube map, then sampling it. Draw 0 sends the 8 "
                       "triangles of an octahedron around the origin (a colour per corner) "
                       "through a geometry shader that emits each triangle to all six faces of "
                       "a 32x32 TEXTURECUBE render target (SV_RenderTargetArrayIndex = face, each "
                       "face's LookAtLH x PerspectiveFovLH(90 degrees), faces shaded "
                       "differently); draw 1 shows the cube unwrapped by longitude/latitude, "
                       "sampled bilinearly with SampleLevel. The cube's six faces are an output "
                       "too.",
        "render_target": {"width": 96, "height": 48},
        "clear_color": [0, 0, 0, 1],
        "resources": {"cube": {"type": "texture2d", "width": size, "height": size, "cube": True,
                               "format": "R8G8B8A8_UNORM", "clear": [0.1, 0.1, 0.1, 1]}},
        "outputs": ["cube"],
        "draws": [
            {"render_targets": ["cube"],
             "shaders": {"vs": {"file": "../shaders/cube.hlsl", "entry": "VSWorld"},
                         "gs": {"file": "../shaders/cube.hlsl", "entry": "GSCube"},
                         "ps": {"file": "../shaders/cube.hlsl", "entry": "PSFace"}},
             "cbuffers": {"b1": [{"matrix": rows(m)} for m in cube_faces()]},
             "rasterizer": {"cull": "none"},
             "input_layout": [{"semantic": "POSITION", "format": "R32G32B32_FLOAT"},
                              {"semantic": "COLOR", "format": "R32G32B32A32_FLOAT"}],
             "vertices": verts},
            {"shaders": {"vs": {"file": "../shaders/cube.hlsl", "entry": "VSScreen"},
                         "ps": {"file": "../shaders/cube.hlsl", "entry": "PSUnwrap"}},
             "textures": {"t0": {"resource": "cube"}},
             "samplers": {"s0": {"filter": "linear"}},
             "vertex_count": 3}],
    }
    (HERE / "cube_target.json").write_text(json.dumps(scene, indent=1) + "\n")


def shadow_pcf() -> None:
    w, h, size = 96, 72, 64
    light_view = look_at_lh([-2.5, 4.0, -1.5], [0, 0, 0], [0, 1, 0])
    light_vp = light_view @ orthographic_lh(7, 7, 0.5, 10)
    view = look_at_lh([0, 3.5, -5.0], [0, 0.3, 0], [0, 1, 0])
    camera_vp = view @ perspective_fov_lh(math.radians(55), w / h, 0.5, 20)

    def quad(c, du, dv, color):
        c, du, dv = (np.asarray(v, np.float64) for v in (c, du, dv))
        p = [c - du - dv, c + du - dv, c + du + dv, c - du + dv]
        pts = [p[0], p[3], p[2], p[0], p[2], p[1]]
        return [{"POSITION": [round(float(x), 6) for x in q], "COLOR": color} for q in pts]

    verts = quad([0, 0, 0], [3, 0, 0], [0, 0, 3], [0.8, 0.8, 0.75, 1])          # floor
    verts += quad([0.3, 1.2, 0.2], [0.6, 0, 0], [0, 0.1, 0.6], [0.9, 0.3, 0.2, 1])   # tilted tile
    verts += quad([-1.0, 0.6, 1.2], [0.35, 0, 0], [0, 0, 0.35], [0.2, 0.5, 0.9, 1])  # small tile
    verts += quad([1.4, 0.8, -0.4], [0, 0.8, 0], [0.25, 0, 0.25], [0.3, 0.8, 0.3, 1])  # post
    matrices = [{"matrix": rows(light_vp)}, {"matrix": rows(camera_vp)}, [1 / size, 0.02]]
    layout = [{"semantic": "POSITION", "format": "R32G32B32_FLOAT"},
              {"semantic": "COLOR", "format": "R32G32B32A32_FLOAT"}]
    scene = {
        "description": "A shadow map filtered with a comparison sampler. Draw 0 renders the "
                       "depth of a floor, two tiles and a post from an orthographic light into a "
                       "64x64 D32_FLOAT texture (no render target, no pixel shader); draw 1 "
                       "draws the scene from the camera with the same texture as an R32_FLOAT "
                       "shader resource, 3x3 SampleCmpLevelZero taps (PCF) with a "
                       "COMPARISON_MIN_MAG_LINEAR_MIP_POINT sampler, LESS_EQUAL, and a depth "
                       "bias of 0.02. The shadow map is an output too.",
        "render_target": {"width": w, "height": h},
        "clear_color": [0.1, 0.1, 0.15, 1],
        "depth_buffer": True,
        "resources": {"shadow": {"type": "texture2d", "width": size, "height": size,
                                 "format": "D32_FLOAT", "clear": 1.0}},
        "outputs": ["shadow"],
        "input_layout": layout,
        "vertices": verts,
        "cbuffers": {"b0": matrices},
        "rasterizer": {"cull": "none"},
        "draws": [
            {"render_targets": [], "depth_stencil_view": "shadow",
             "shaders": {"vs": {"file": "../shaders/shadow.hlsl", "entry": "VSLight"}}},
            {"shaders": {"vs": {"file": "../shaders/shadow.hlsl", "entry": "VSScene"},
                         "ps": {"file": "../shaders/shadow.hlsl", "entry": "PSScene"}},
             "textures": {"t0": {"resource": "shadow"}},
             "samplers": {"s0": {"filter": "linear", "comparison": "LESS_EQUAL",
                                 "address": "clamp"}}}],
    }
    (HERE / "shadow_pcf.json").write_text(json.dumps(scene, indent=1) + "\n")


if __name__ == "__main__":
    floor()
    sphere()
    cube_target()
    shadow_pcf()
