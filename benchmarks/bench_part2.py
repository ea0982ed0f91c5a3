"""Time pipeline part 2 through scene files (run by hand, not a test).

    python benchmarks/bench_part2.py [NAME ...] [--runs N] [--profile NAME]

1. ``cube_shadow``: the cube shadow pass of the book's Appendix 7 (app7_vs/gs/ps_shadow_cube.hlsl,
   unchanged): 10,000 triangles around a point light, the GS sending each to the six faces of a
   512x512 R16_UNORM TEXTURECUBE render target (SV_RenderTargetArrayIndex) with a D16_UNORM
   cube depth buffer, cull none.  Target: <= 2 s.
2. ``oit``: Appendix 9's order-independent transparency at 800x600 (the corrected copies of the
   fill and resolve shaders in tutorials/ch4_deferred): three overlapping window-sized quads
   appended to per-pixel linked lists (IncrementCounter, InterlockedExchange), then the
   full-window resolve pass.  Target: <= 1 s.
3. ``compute_1m``: a 1,048,576-thread dispatch (128x128 groups of 8x8) of
   tests/differential/shaders/compute.hlsl writing a 1024x1024 R32G32B32A32_FLOAT UAV.

Each is a scene (hlslpy.scene.parse) and the time is a whole frame as hlslpy.scene.render
measures it: resource creation, clears, every step (shader compilation excluded).  Reports
the minimum and median of N runs (the machine is shared: the minimum is the figure);
``--profile NAME`` prints where the time of one frame of that benchmark goes.
"""

from __future__ import annotations

import argparse
import cProfile
import math
import pstats
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))                     # run from a source checkout

from hlslpy import xmath as xm  # noqa: E402
from hlslpy.scene import Scene, parse, render  # noqa: E402

LISTINGS = ROOT / "tutorials" / "book" / "listings"
CH4 = ROOT / "tutorials" / "ch4_deferred"
SHADERS = ROOT / "tests" / "differential" / "shaders"


def hlsl_rows(m: np.ndarray) -> list[list[float]]:
    """A DirectXMath (row-vector) matrix as the rows of the HLSL matrix that ``mul(M, v)``
    shaders (Appendix 7's) need: its transpose."""
    return np.asarray(m, np.float64).T.tolist()


def cube_shadow_scene(triangles: int = 10_000, size: int = 512) -> Scene:
    """Appendix 7 at 512x512 per face: triangles of ~0.2 units facing the light, scattered on
    shells of radius 1.5..7 around it, so every face gets about a sixth of them."""
    rng = np.random.default_rng(7)
    centres = rng.normal(size=(triangles, 3))
    centres /= np.linalg.norm(centres, axis=1, keepdims=True)
    centres *= rng.uniform(1.5, 7.0, size=(triangles, 1))
    corners = centres[:, None, :] + rng.uniform(-0.2, 0.2, size=(triangles, 3, 3))
    verts = [{"POSITION": [round(float(c), 5) for c in p]} for p in corners.reshape(-1, 3)]
    near, far = 0.05, 8.0
    at = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))
    up = ((0, 1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1), (0, 1, 0), (0, 1, 0))
    proj = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV2, 1.0, near, far)
    eye = xm.XMVectorSet(0.0, 0.0, 0.0, 1.0)
    faces = [xm.XMMatrixMultiply(xm.XMMatrixLookAtLH(eye, xm.XMVectorSet(*a, 1.0),
                                                     xm.XMVectorSet(*u, 0.0)), proj)
             for a, u in zip(at, up, strict=True)]
    light = [[0, 0, 0, 1], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0],
             [1, 0, far, 0], [0, 0, 0, 0], [near, far, 0, 0]]
    return parse({
        "render_target": {"width": 1, "height": 1},
        "resources": {
            "linear": {"type": "texture2d", "width": size, "height": size, "cube": True,
                       "format": "R16_UNORM", "clear": [1, 1, 1, 1]},
            "depth": {"type": "texture2d", "width": size, "height": size, "cube": True,
                      "format": "D16_UNORM", "clear": 1.0}},
        "outputs": ["linear"],
        "draws": [{
            "render_targets": ["linear"], "depth_stencil_view": "depth",
            "shaders": {"vs": {"file": str(LISTINGS / "app7_vs_shadow_cube.hlsl")},
                        "gs": {"file": str(LISTINGS / "app7_gs_shadow_cube.hlsl")},
                        "ps": {"file": str(LISTINGS / "app7_ps_shadow_cube.hlsl")}},
            "cbuffers": {"b1": [{"matrix": hlsl_rows(m)} for m in faces],
                         "b2": [{"matrix": np.identity(4).tolist()}],
                         "b3": light},
            "rasterizer": {"cull": "none"},
            "input_layout": [{"semantic": "POSITION", "format": "R32G32B32_FLOAT"}],
            "vertices": verts}],
    })


OIT_VS = """
struct VSIn { float3 pos : POSITION; float2 uv : TEXCOORD0; };
struct VSOut { float4 position : SV_POSITION; float2 tuv : TEXCOORD0; };
VSOut main(VSIn v) { VSOut o; o.position = float4(v.pos, 1.0); o.tuv = v.uv; return o; }
"""


def oit_scene(width: int = 800, height: int = 600) -> Scene:
    """Appendix 9's fill (three overlapping quads, each its 1x1 texture's colour) and resolve."""
    def quad(x0: float, y0: float, x1: float, y1: float, z: float) -> list[dict[str, Any]]:
        p = [(x0, y0), (x1, y0), (x0, y1), (x1, y0), (x1, y1), (x0, y1)]
        return [{"POSITION": [x, y, z], "TEXCOORD": [0.5, 0.5]} for x, y in p]

    layout = [{"semantic": "POSITION", "format": "R32G32B32_FLOAT"},
              {"semantic": "TEXCOORD", "format": "R32G32_FLOAT"}]
    fill = {"file": str(CH4 / "app9_ps_oit_fill.fixed.hlsl")}
    draws = []
    for rect, z, color in (((-0.9, 0.8, 0.5, -0.5), 0.5, [0.9, 0.1, 0.1, 0.5]),
                           ((-0.4, 0.9, 0.9, -0.2), 0.3, [0.1, 0.3, 0.9, 0.6]),
                           ((-0.6, 0.3, 0.7, -0.9), 0.7, [0.1, 0.9, 0.2, 0.4])):
        draws.append({"shaders": {"vs": {"source": OIT_VS}, "ps": fill},
                      "blend": {"write_mask": ""}, "input_layout": layout,
                      "vertices": quad(*rect, z),
                      "textures": {"t0": {"pattern": "solid", "size": [1, 1], "color": color}},
                      "samplers": {"s0": {"filter": "point"}}})
    draws.append({"shaders": {"vs": {"source": OIT_VS},
                              "ps": {"file": str(CH4 / "app9_ps_oit_resolve.fixed.hlsl")}},
                  "blend": {"src": "ONE", "dst": "SRC_ALPHA", "src_alpha": "ONE", "dst_alpha": "ZERO"},
                  "input_layout": layout, "vertices": quad(-1, 1, 1, -1, 0.5)})
    return parse({
        "render_target": {"width": width, "height": height},
        "clear_color": [0.1, 0.12, 0.16, 1.0],
        "resources": {
            "head": {"type": "texture2d", "width": width, "height": height,
                     "format": "R32_UINT", "clear": [0xFFFFFFFF]},
            "nodes": {"type": "structured_buffer", "stride": 12, "count": width * height * 8,
                      "counter": True}},
        "rasterizer": {"cull": "none"},
        "uavs": {"u1": "head", "u2": "nodes"},
        "draws": draws,
    })


def compute_scene(side: int = 1024) -> Scene:
    groups = side // 8
    return parse({
        "render_target": {"width": 1, "height": 1},
        "resources": {"image": {"type": "texture2d", "width": side, "height": side,
                                "format": "R32G32B32A32_FLOAT"}},
        "outputs": ["image"],
        "draws": [{"dispatch": [groups, groups, 1],
                   "shaders": {"cs": {"file": str(SHADERS / "compute.hlsl"), "entry": "CSMain"}},
                   "uavs": {"u1": "image"}}],
    })


BENCHMARKS = {"cube_shadow": (cube_shadow_scene, 2.0), "oit": (oit_scene, 1.0),
              "compute_1m": (compute_scene, None)}


def check(name: str, result: Any) -> None:
    """A frame that drew nothing is a broken benchmark, not a fast one."""
    if name == "cube_shadow":
        faces = result.outputs["linear"][..., 0]
        covered = (faces < 1.0).mean(axis=(1, 2))
        assert covered.min() > 0.05, f"a cube face is (almost) empty: {covered}"
    elif name == "oit":
        img = result.targets[0]
        assert len(np.unique(img.reshape(-1, 4), axis=0)) >= 6, "the resolve drew nothing"
    else:
        img = result.outputs["image"][0]
        assert math.isclose(float(img[..., 3].max()), 1.0) and img[..., 2].max() > 0.3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--profile", choices=sorted(BENCHMARKS))
    ap.add_argument("names", nargs="*", help=f"some of {', '.join(BENCHMARKS)} (default: all)")
    args = ap.parse_args()
    unknown = [n for n in args.names if n not in BENCHMARKS]
    if unknown:
        ap.error(f"unknown benchmark {unknown[0]!r}; choose from {', '.join(BENCHMARKS)}")
    for name in args.names or list(BENCHMARKS):
        make, target = BENCHMARKS[name]
        scene = make()
        result = render(scene, frames=1)                 # compiles, and checks the picture
        check(name, result)
        times = render(scene, frames=args.runs).frame_ms
        cpu = []
        for _ in range(args.runs):                      # CPU time: steady on a shared machine
            t0 = time.process_time()
            render(scene, frames=1)
            cpu.append(time.process_time() - t0)
        best = min(times) / 1000
        verdict = "" if target is None else f" (target <= {target:g} s: {'met' if best <= target else 'MISSED'})"
        print(f"{name}: min {best:.3f} s, median {statistics.median(times) / 1000:.3f} s "
              f"over {len(times)} frames{verdict}; CPU time of a whole render() call "
              f"(with set-up) min {min(cpu):.3f} s")
        if args.profile == name:
            prof = cProfile.Profile()
            prof.enable()
            render(scene, frames=1)
            prof.disable()
            pstats.Stats(prof).sort_stats("cumulative").print_stats(25)


if __name__ == "__main__":
    main()
