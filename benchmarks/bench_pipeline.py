"""Time whole draws through the reference pipeline (run by hand, not a test).

    python benchmarks/bench_pipeline.py [--profile]

1. The book's lit sphere (Appendix 2, Fig. 3.5 b): a UV sphere of 1600 triangles / 861 vertices
   (the author's CreateSphere(1600): 40 segments around, 20 rings), Blinn-Phong
   app2_vs_phong.hlsl + app2_ps_phong.hlsl, 800x600 R8G8B8A8_UNORM + D24_UNORM_S8_UINT, cull
   none, depth test on (the book's states).
2. A full-screen textured quad at 1280x720: ch2_09_vs_tex_full.hlsl + ch2_09_ps_texture.hlsl,
   a 512x512 mipmapped texture, trilinear WRAP sampler (Sect. 2.9), triangle strip.

Reports the best and median seconds per frame (clear + draw), the best CPU time of the process
per frame (on a machine shared with other work the wall-clock figures include waiting for a
core; the CPU time mostly does not), and the peak memory the frame allocates (tracemalloc),
then, with --profile, where the time of one frame goes.

Where lavapipe works (tests/differential/vulkan_ref.py: missing() is None), the same two frames
are also built as scene files (hlslpy.scene.parse) and timed on both renderers side by side,
with the differential scenes lit_sphere.json and texture_mips_minify.json.  A scene frame is
the whole frame on both sides: resource creation and upload, clears, draws, read-back
(shader compilation excluded: warmed up first).  lavapipe runs multithreaded native code, so
the ratio is a scale, not a target.
"""

from __future__ import annotations

import cProfile
import pstats
import statistics
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))                     # run from a source checkout

import hlslpy  # noqa: E402
from hlslpy import xmath as xm  # noqa: E402
from hlslpy.pipeline.clip import Viewport  # noqa: E402
from hlslpy.pipeline.context import create_device  # noqa: E402
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc  # noqa: E402
from hlslpy.pipeline.resources import (  # noqa: E402
    BufferDesc,
    SubresourceData,
    Texture,
    Texture2DDesc,
)
from hlslpy.pipeline.states import DepthStencilDesc, RasterizerDesc, SamplerDesc  # noqa: E402

LISTINGS = ROOT / "tutorials" / "book" / "listings"


def uv_sphere(count: int = 1600) -> tuple[np.ndarray, np.ndarray]:
    """The author's CreateSphere(count): A = sqrt(count) segments, B = A / 2 rings, (A+1)(B+1)
    vertices (pos, normal = pos, colour, tex), 2AB triangles."""
    a = int(round(np.sqrt(count)))
    b = a // 2
    i, j = np.meshgrid(np.arange(b + 1), np.arange(a + 1), indexing="ij")
    th, ph = np.pi * i / b, 2 * np.pi * j / a
    pos = np.stack([np.cos(ph) * np.sin(th), np.cos(th), np.sin(ph) * np.sin(th)], -1).reshape(-1, 3)
    col = np.broadcast_to([0.5, 0.2, 0.7, 1.0], (pos.shape[0], 4))
    tex = np.stack([j / a, i / b], -1).reshape(-1, 2)
    verts = np.concatenate([pos, pos, col, tex], axis=1).astype(np.float32)
    ii, jj = np.meshgrid(np.arange(b), np.arange(a), indexing="ij")
    v00 = ii * (a + 1) + jj
    v01, v10, v11 = v00 + 1, v00 + a + 1, v00 + a + 2
    tris = np.stack([np.stack([v00, v10, v11], -1), np.stack([v00, v11, v01], -1)], 2)
    return verts, tris.reshape(-1).astype(np.uint32)


def sphere_scene():
    dev, ctx = create_device()
    vs = dev.create_vertex_shader(hlslpy.compile(LISTINGS / "app2_vs_phong.hlsl"))
    ps = dev.create_pixel_shader(hlslpy.compile(LISTINGS / "app2_ps_phong.hlsl"))
    layout = dev.create_input_layout([
        InputElementDesc("POSITION", 0, "R32G32B32_FLOAT", 0, 0),
        InputElementDesc("NORMAL", 0, "R32G32B32_FLOAT", 0, APPEND_ALIGNED_ELEMENT),
        InputElementDesc("COLOR", 0, "R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT),
        InputElementDesc("TEXCOORD", 0, "R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT)], vs)
    verts, idx = uv_sphere(1600)
    vb = dev.create_buffer(BufferDesc(verts.nbytes, "IMMUTABLE", "VERTEX_BUFFER"), SubresourceData(verts))
    ib = dev.create_buffer(BufferDesc(idx.nbytes, "IMMUTABLE", "INDEX_BUFFER"), SubresourceData(idx))
    w, h = 800, 600
    eye = xm.XMVectorSet(0, 0, 3, 1)
    view = xm.XMMatrixLookToLH(eye, xm.XMVectorSet(0, 0, -1, 0), xm.XMVectorSet(0, 1, 0, 0))
    proj = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV4, w / h, 0.1, 100.0)
    cbuf = np.concatenate([[0, 0, 0, 0], xm.XMMatrixMultiply(view, proj).ravel(),
                           xm.XMMatrixIdentity().ravel(), [1, 1, 1, 1], [1.8, 1.8, 3.0, 1],
                           [-1, 0, 0, 0], [1, 0, 0, 0], [0, 0, 3, 1]]).astype(np.float32)
    cb = dev.create_buffer(BufferDesc(224, "DEFAULT", "CONSTANT_BUFFER"), SubresourceData(cbuf))
    rt = dev.create_texture2d(Texture2DDesc(w, h, format="R8G8B8A8_UNORM", bind_flags="RENDER_TARGET"))
    ds = dev.create_texture2d(Texture2DDesc(w, h, format="D24_UNORM_S8_UINT", bind_flags="DEPTH_STENCIL"))
    rtv, dsv = dev.create_render_target_view(rt), dev.create_depth_stencil_view(ds)
    ctx.om_set_render_targets([rtv], dsv)
    ctx.rs_set_viewports([Viewport(0, 0, w, h)])
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none")))
    ctx.om_set_depth_stencil_state(dev.create_depth_stencil_state(DepthStencilDesc()), 0)
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_vertex_buffers(0, [vb], [48], [0])
    ctx.ia_set_index_buffer(ib, "R32_UINT", 0)
    ctx.ia_set_primitive_topology("TRIANGLELIST")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)
    ctx.vs_set_constant_buffers(0, [cb])

    def frame() -> None:
        ctx.clear_render_target_view(rtv, (0, 0, 0, 1))
        ctx.clear_depth_stencil_view(dsv, "DEPTH|STENCIL", 1.0, 0)
        ctx.draw_indexed(idx.size, 0, 0)

    return frame, ctx, rt


def quad_scene():
    dev, ctx = create_device()
    vs = dev.create_vertex_shader(hlslpy.compile(Path(ROOT, "tutorials/book/listings/ch2_09_vs_tex_full.hlsl")))
    ps = dev.create_pixel_shader(hlslpy.compile(LISTINGS / "ch2_09_ps_texture.hlsl"))
    layout = dev.create_input_layout([
        InputElementDesc("POSITION", 0, "R32G32_FLOAT", 0, 0),
        InputElementDesc("COLOR", 0, "R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT),
        InputElementDesc("TEXCOORD", 0, "R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT)], vs)
    verts = np.array([[-1, 1, 1, 0, 0, 1, 0, 0], [-1, -1, 0, 1, 0, 1, 0, 1],
                      [1, 1, 0, 0, 1, 1, 1, 0], [1, -1, 1, 1, 0, 1, 1, 1]], np.float32)
    vb = dev.create_buffer(BufferDesc(verts.nbytes, "IMMUTABLE", "VERTEX_BUFFER"), SubresourceData(verts))
    cb = dev.create_buffer(BufferDesc(16, "DEFAULT", "CONSTANT_BUFFER"), SubresourceData(np.zeros(4, np.float32)))
    yy, xx = np.mgrid[0:512, 0:512]
    img = np.stack([(xx * 255 // 511), (yy * 255 // 511), ((xx // 32 + yy // 32) % 2) * 255,
                    np.full_like(xx, 255)], -1).astype(np.uint8)
    tex = Texture.from_image(img, mips=0)
    srv = dev.create_shader_resource_view(tex)
    smp = dev.create_sampler_state(SamplerDesc(filter="MIN_MAG_MIP_LINEAR", address_u="WRAP",
                                               address_v="WRAP", address_w="WRAP",
                                               comparison_func="ALWAYS", min_lod=0))
    w, h = 1280, 720
    rt = dev.create_texture2d(Texture2DDesc(w, h, format="R8G8B8A8_UNORM", bind_flags="RENDER_TARGET"))
    rtv = dev.create_render_target_view(rt)
    ctx.om_set_render_targets([rtv], None)
    ctx.rs_set_viewports([Viewport(0, 0, w, h)])
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none")))
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_vertex_buffers(0, [vb], [32], [0])
    ctx.ia_set_primitive_topology("TRIANGLESTRIP")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)
    ctx.vs_set_constant_buffers(0, [cb])
    ctx.ps_set_shader_resources(0, [srv])
    ctx.ps_set_samplers(0, [smp])

    def frame() -> None:
        ctx.clear_render_target_view(rtv, (0, 0, 0, 1))
        ctx.draw(4, 0)

    return frame, ctx, rt


def measure(name: str, make, repeat: int = 7, profile: bool = False) -> None:
    frame, ctx, rt = make()
    frame()                                          # compile, warm caches
    times, cpu = [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        frame()
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    tracemalloc.start()
    frame()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    s = ctx.last_draw
    print(f"{name}: best {min(times):.3f} s, median {statistics.median(times):.3f} s per frame "
          f"(CPU time: best {min(cpu):.3f} s); peak {peak / 2**20:.0f} MiB; "
          f"{s.vertices_shaded} vertices, {s.quads} quads, {s.pixels_written} pixels written")
    if profile:
        pr = cProfile.Profile()
        pr.enable()
        frame()
        pr.disable()
        pstats.Stats(pr).sort_stats("cumulative").print_stats(25)


# --------------------------------------------------------------------------------------------
# the same frames as scenes, hlslpy and lavapipe side by side


def _rows(floats: np.ndarray) -> list[list[float]]:
    """Constant-buffer bytes as the scene format's 16-byte registers (raw, no packing)."""
    return [[float(v) for v in r] for r in np.asarray(floats, np.float32).reshape(-1, 4)]


def sphere_scene_dict() -> dict:
    """sphere_scene() as a scene file: same mesh, shaders, constants and states."""
    verts, idx = uv_sphere(1600)
    eye = xm.XMVectorSet(0, 0, 3, 1)
    view = xm.XMMatrixLookToLH(eye, xm.XMVectorSet(0, 0, -1, 0), xm.XMVectorSet(0, 1, 0, 0))
    proj = xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV4, 800 / 600, 0.1, 100.0)
    cbuf = np.concatenate([[0, 0, 0, 0], xm.XMMatrixMultiply(view, proj).ravel(),
                           xm.XMMatrixIdentity().ravel(), [1, 1, 1, 1], [1.8, 1.8, 3.0, 1],
                           [-1, 0, 0, 0], [1, 0, 0, 0], [0, 0, 3, 1]])
    names = (("POSITION", 0, 3), ("NORMAL", 3, 6), ("COLOR", 6, 10), ("TEXCOORD", 10, 12))
    return {
        "render_target": {"width": 800, "height": 600, "clear": [0, 0, 0, 1]},
        "depth_buffer": {"format": "D24_UNORM_S8_UINT", "clear": 1.0},
        "shaders": {"vs": {"file": str(LISTINGS / "app2_vs_phong.hlsl")},
                    "ps": {"file": str(LISTINGS / "app2_ps_phong.hlsl")}},
        "cbuffers": {"b0": _rows(cbuf)},
        "input_layout": [{"semantic": "POSITION", "format": "R32G32B32_FLOAT"},
                         {"semantic": "NORMAL", "format": "R32G32B32_FLOAT"},
                         {"semantic": "COLOR", "format": "R32G32B32A32_FLOAT"},
                         {"semantic": "TEXCOORD", "format": "R32G32_FLOAT"}],
        "vertices": [{n: [float(x) for x in v[a:b]] for n, a, b in names} for v in verts],
        "indices": [int(i) for i in idx],
        "rasterizer": {"cull": "none"},
    }


def quad_scene_dict(folder: Path) -> dict:
    """quad_scene() as a scene file (the texture goes to ``folder`` as a .npy)."""
    yy, xx = np.mgrid[0:512, 0:512]
    img = np.stack([(xx * 255 // 511), (yy * 255 // 511), ((xx // 32 + yy // 32) % 2) * 255,
                    np.full_like(xx, 255)], -1).astype(np.uint8)
    np.save(folder / "quad_texture.npy", img)
    verts = [[-1, 1, 1, 0, 0, 1, 0, 0], [-1, -1, 0, 1, 0, 1, 0, 1],
             [1, 1, 0, 0, 1, 1, 1, 0], [1, -1, 1, 1, 0, 1, 1, 1]]
    return {
        "render_target": {"width": 1280, "height": 720, "clear": [0, 0, 0, 1]},
        "shaders": {"vs": {"file": str(LISTINGS / "ch2_09_vs_tex_full.hlsl")},
                    "ps": {"file": str(LISTINGS / "ch2_09_ps_texture.hlsl")}},
        "cbuffers": {"b0": [[0, 0, 0, 0]]},
        "textures": {"t0": {"file": "quad_texture.npy", "mip_levels": 0}},
        "samplers": {"s0": {"filter": "linear", "address": "wrap", "min_lod": 0}},
        "input_layout": [{"semantic": "POSITION", "format": "R32G32_FLOAT"},
                         {"semantic": "COLOR", "format": "R32G32B32A32_FLOAT"},
                         {"semantic": "TEXCOORD", "format": "R32G32_FLOAT"}],
        "vertices": [{"POSITION": v[:2], "COLOR": v[2:6], "TEXCOORD": v[6:]} for v in verts],
        "topology": "trianglestrip",
        "rasterizer": {"cull": "none"},
    }


def _best_median(times: list[float]) -> str:
    return f"best {min(times):.3f} s, median {statistics.median(times):.3f} s"


def compare_with_lavapipe(repeat: int = 5) -> None:
    """Time each scene frame on hlslpy (hlslpy.scene.render) and on lavapipe."""
    sys.path.insert(0, str(ROOT / "tests" / "differential"))
    try:
        import vulkan_ref
    except ImportError as exc:
        print(f"lavapipe comparison skipped: {exc}")
        return
    why = vulkan_ref.missing()
    if why is not None:
        print(f"lavapipe comparison skipped: {why} ({vulkan_ref.INSTALL_HINT})")
        return
    from hlslpy.scene import load, parse, render

    scenes_dir = ROOT / "tests" / "differential" / "scenes"
    with tempfile.TemporaryDirectory() as tmp:
        scenes = [("lit sphere 1600 tris 800x600", lambda: parse(sphere_scene_dict(), ROOT)),
                  ("textured quad 1280x720", lambda: parse(quad_scene_dict(Path(tmp)), tmp)),
                  ("scene lit_sphere.json", lambda: load(scenes_dir / "lit_sphere.json")),
                  ("scene texture_mips_minify.json",
                   lambda: load(scenes_dir / "texture_mips_minify.json"))]
        print(f"\nwhole frames as scenes, {repeat} runs each after a warm-up (hlslpy | lavapipe):")
        for name, make in scenes:
            scene = make()
            ours = render(scene, frames=repeat + 1).frame_ms[1:]
            try:
                vulkan_ref.render_result(scene)                  # compile, create the device
                theirs = []
                for _ in range(repeat):
                    t = time.perf_counter()
                    vulkan_ref.render_result(scene)
                    theirs.append(time.perf_counter() - t)
                ref = _best_median(theirs)
                ratio = f"{statistics.median(ours) / 1000 / statistics.median(theirs):.1f}x"
            except vulkan_ref.LavapipeError as exc:
                ref, ratio = f"cannot render: {exc}", "-"
            print(f"  {name}: hlslpy {_best_median([t / 1000 for t in ours])} | "
                  f"lavapipe {ref} | hlslpy/lavapipe (median) {ratio}")


if __name__ == "__main__":
    prof = "--profile" in sys.argv
    measure("lit sphere 1600 tris 800x600", sphere_scene, profile=prof)
    measure("textured quad 1280x720", quad_scene, profile=prof)
    compare_with_lavapipe()
