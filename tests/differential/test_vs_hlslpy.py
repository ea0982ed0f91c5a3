"""hlslpy's pipeline against the lavapipe reference, scene by scene, both rendered at test time.

Metric: per channel, the absolute difference in 8-bit steps (float targets are scaled by 255 the
same way).  The resources a scene lists in ``outputs`` are compared too (OUTPUTS_ALLOWED).  A pixel *differs* when any channel is off by more than one step; docs/scene-format.md
allows +-1 because values landing exactly on .5 flip with tiny interpolation differences.  Each
scene states how many differing pixels it tolerates and why.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scene_files import SCENE_FILES

from hlslpy.pipeline.errors import PipelineError
from hlslpy.scene import Scene, load

# Differing pixels allowed per scene (of W*H).  0 where both implement the same exact D3D11
# rule (fixed-point rasterization with the top-left rule, diamond-exit line coverage, point
# coverage, depth compare, blend arithmetic on UNORM8, point sampling, addressing, mip selection
# at an exact LOD).  Measured with a first wiring of Scene to the pipeline: every scene below
# with 0 matched to +-1 step; the others are documented where they are.
ALLOWED: dict[str, int] = {
    "triangle_colors": 0,
    "quad_indexed": 0,
    "strip_cut": 0,
    "texture_point_checker": 0,
    "texture_addressing": 0,
    "texture_mips_minify": 0,
    "depth_test": 0,
    "cull_back": 0,
    "cull_front": 0,
    "cull_none_ccw": 0,
    "blend_alpha": 0,
    "blend_additive": 0,
    "scissor": 0,
    "points": 0,
    "vertex_id": 0,
    "viewport_depth": 0,
    # Known difference (lavapipe's, not D3D11's): a y-major line drawn upwards from exactly a
    # pixel centre loses its first pixel there (a plain LINELIST from (8.5, 56.5) to (8.5, 8.5)
    # lights 47 pixels on lavapipe, 48 downwards); the quad's edge v3 -> v0 is such a line.
    "wireframe": 1,
    "mrt": 0,
    # Known difference: both cover the same pixels, but along a line hlslpy interpolates the
    # attributes at the pixel centre projected onto the line and lavapipe at the major-axis
    # parameter; on the linestrip's 1:2 colour-gradient segment that is up to 3 steps
    # (10 pixels measured).
    "lines": 16,
    # pow(x, 32) and normalize() in float32 on both sides: +-1 (0 pixels beyond measured).
    "lit_sphere": 46,               # <= 0.5% of 9216
    # Known differences (lavapipe's, not D3D11's): its LOD is Vulkan's max(|dUV/dx|, |dUV/dy|)
    # footprint where D3D's (and hlslpy's) is the ideal orthogonal-Jacobian one, and its log2 is
    # an approximation (at 3.2 texels per pixel it blends mips 1 and 2 about 36:64 instead of
    # 32:68, measured), so its trilinear weights differ by a few percent: up to 8 steps at the
    # checker edges of the receding floor (1407 pixels measured).  texture_mips_minify checks
    # mip selection exactly instead, at an LOD where no such approximation shows.
    "texture_mips_floor": 1700,     # <= 14% of 12288
    # Part 2 (geometry shaders, stencil, layered targets, comparison sampling, UAVs, compute).
    "gs_thick_lines": 0,
    "gs_point_sprites": 0,
    "gs_adjacency": 0,
    "stencil_mask": 0,
    "cube_target": 0,
    # The shadow map's depths differ by up to 1.5e-4 (see DEPTH_TOLERANCE); where a comparison
    # tap lands on such a texel at a shadow edge it flips, one of 9 taps of 65% light: 15 steps
    # (2 pixels measured).
    "shadow_pcf": 4,
    "compute_uav": 0,
    "oit_linked_list": 0,
    "array_targets": 0,
}

# Differing texels allowed per output resource ("scene.resource"), with the same metric for
# colour formats, exact equality for UINT formats and structured buffers, and for depth
# textures a difference above DEPTH_TOLERANCE (or any stencil difference).
OUTPUTS_ALLOWED: dict[str, int] = {
    "cube_target.cube": 0,
    "shadow_pcf.shadow": 0,
    "compute_uav.image": 0,
    "array_targets.first": 0,
    "array_targets.second": 0,
}
# Depth: hlslpy sets up the depth plane over the snapped (16.8 fixed-point) vertex positions, as
# D3D11.3 3.4.1 requires, lavapipe over the unsnapped ones (shadow-map texel (20, 10) on the
# floor of shadow_pcf: the plane through the snapped vertices gives 0.6488183, hlslpy 0.6488184;
# through the unsnapped ones 0.6488144, lavapipe 0.6488144). The difference is at most the depth
# slope times the snapping error (1/512 pixel): 1.5e-4 on the steepest surface; 2^-12 allows it.
DEPTH_TOLERANCE = 2.0 ** -12


def _pipeline_render():
    try:
        from hlslpy.scene import render_with_pipeline
    except ImportError:
        pytest.skip("hlslpy scene rendering not wired yet")
    return render_with_pipeline


def _targets(result) -> list[np.ndarray]:
    """render_with_pipeline's result as a list of float (H, W, 4) images, target 0 first."""
    if isinstance(result, np.ndarray):
        return [result]
    if hasattr(result, "targets"):
        return list(result.targets)
    return list(result)


def steps(img: np.ndarray, srgb: bool = False) -> np.ndarray:
    """Decoded values -> the 8-bit codes the target stores (sRGB-encoded colour for _SRGB)."""
    v = np.clip(np.asarray(img, np.float64), 0, 1)
    if srgb:
        c = v[..., :3]
        v = v.copy()
        v[..., :3] = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    return np.floor(v * 255 + 0.5)


def differing(a: np.ndarray, b: np.ndarray, scene: Scene, k: int) -> np.ndarray:
    """Mask of pixels where some channel differs by more than one 8-bit step."""
    fmt = scene.render_targets[k].format.dxgi_name
    if fmt.endswith("_FLOAT"):
        diff = np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64)) * 255
    else:
        srgb = fmt.endswith("_SRGB")
        diff = np.abs(steps(a, srgb) - steps(b, srgb))
    return np.any(diff > 1, axis=-1)


def test_every_scene_has_a_budget() -> None:
    assert sorted(ALLOWED) == sorted(p.stem for p in SCENE_FILES)
    outputs = [f"{p.stem}.{name}" for p in SCENE_FILES for name in load(p).outputs]
    assert sorted(OUTPUTS_ALLOWED) == sorted(outputs)


def differing_output(a: np.ndarray, b: np.ndarray, scene: Scene, name: str) -> np.ndarray:
    """Mask of differing texels (elements) of an output resource, see OUTPUTS_ALLOWED."""
    r = scene.resources[name]
    if r.kind == "structured_buffer" or r.format.dxgi_name.endswith("_UINT"):
        return np.any(a != b, axis=-1)
    if r.is_depth:
        return (np.abs(a[..., 0].astype(np.float64) - b[..., 0]) > DEPTH_TOLERANCE) | \
            (a[..., 1] != b[..., 1])
    if r.format.dxgi_name.endswith("_FLOAT"):
        diff = np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64)) * 255
    else:
        srgb = r.format.dxgi_name.endswith("_SRGB")
        diff = np.abs(steps(a, srgb) - steps(b, srgb))
    return np.any(diff > 1, axis=-1)


@pytest.mark.parametrize("path", SCENE_FILES, ids=[p.stem for p in SCENE_FILES])
def test_hlslpy_matches_lavapipe(lavapipe, path: Path) -> None:
    render_with_pipeline = _pipeline_render()
    scene = load(path)
    try:
        ours_result = render_with_pipeline(scene)
        ours = _targets(ours_result)
    except PipelineError as exc:
        if "not supported yet" in str(exc):        # e.g. wireframe fill: flips once it lands
            pytest.xfail(f"hlslpy: {exc}")
        raise
    ref_result = lavapipe.render_result(scene)
    ref = ref_result.targets
    for name in scene.outputs:
        mine, theirs = ours_result.outputs[name], ref_result.outputs[name]
        assert mine.shape == theirs.shape, f"{name}: shape {mine.shape} != {theirs.shape}"
        bad = differing_output(mine, theirs, scene, name)
        key = f"{path.stem}.{name}"
        assert int(bad.sum()) <= OUTPUTS_ALLOWED[key], (
            f"output {name}: {int(bad.sum())} texels differ (allowed {OUTPUTS_ALLOWED[key]}); "
            f"first (slice, y, x): {np.argwhere(bad)[:5].tolist()}")
    assert len(ours) >= 1
    for k, (a, b) in enumerate(zip(ours, ref, strict=False)):
        assert a.shape == b.shape, f"target {k}: shape {a.shape} != {b.shape}"
        bad = differing(a, b, scene, k)
        n = int(bad.sum())
        where = np.argwhere(bad)[:5].tolist()
        assert n <= ALLOWED[path.stem], (
            f"target {k}: {n} pixels differ by more than 1/255 (allowed {ALLOWED[path.stem]}); "
            f"first (y, x): {where}")
