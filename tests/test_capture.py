"""Frame capture, save/load and replay (bit-identical render targets)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hlslpy
from hlslpy.debug.capture import Capture, CaptureError, capture, replay
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, Texture2DDesc
from hlslpy.pipeline.states import DepthStencilDesc, RasterizerDesc

L = Path(__file__).resolve().parent.parent / "tutorials" / "book" / "listings"


def triangle_frame(out: dict) -> None:
    """Sections 2.5/2.6: the coloured triangle, vertex data written through Map/Unmap."""
    dev, ctx = hlslpy.create_device()
    rt = dev.create_texture2d(Texture2DDesc(64, 48, format="R8G8B8A8_UNORM", bind_flags="RENDER_TARGET"))
    rtv = dev.create_render_target_view(rt)
    ctx.om_set_render_targets([rtv], None)
    ctx.rs_set_viewports([Viewport(0, 0, 64, 48, 0.0, 1.0)])
    ctx.clear_render_target_view(rtv, (0.1, 0.2, 0.3, 1.0))
    vs = dev.create_vertex_shader(L / "ch2_05_vs_passthrough.hlsl")
    ps = dev.create_pixel_shader(L / "ch2_06_ps_color.hlsl")
    layout = dev.create_input_layout([
        InputElementDesc("POSITION", 0, "R32G32_FLOAT", 0, 0),
        InputElementDesc("COLOR", 0, "R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT)], vs)
    vb = dev.create_buffer(BufferDesc(72, "D3D11_USAGE_DYNAMIC", "D3D11_BIND_VERTEX_BUFFER", "D3D11_CPU_ACCESS_WRITE"))
    mapped = ctx.map(vb, 0, "D3D11_MAP_WRITE_DISCARD")
    verts = np.array([[0.0, 0.8, 1, 0, 0, 1], [-0.6, -0.8, 0, 1, 0, 1], [0.6, -0.8, 0, 0, 1, 1]], np.float32)
    mapped.write(verts.tobytes())
    ctx.unmap(vb, 0)
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_vertex_buffers(0, [vb], [24], [0])
    ctx.ia_set_primitive_topology("TRIANGLELIST")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="NONE")))
    ctx.om_set_depth_stencil_state(dev.create_depth_stencil_state(DepthStencilDesc(depth_enable=False)), 0)
    ctx.draw(3, 0)
    out["image"] = np.array(rt.raw)


def test_capture_save_load_replay_is_bit_identical(tmp_path):
    out: dict = {}
    cap = capture(lambda: triangle_frame(out))
    names = [e.call for e in cap.events]
    assert "draw" in names and "_restore_contents" in names
    assert cap.events[names.index("draw")].name == "ID3D11DeviceContext::Draw"
    path = tmp_path / "frame.hlslcap"
    cap.save(path)
    back = Capture.load(path)
    r = replay(back)
    rt = r.objects[back.events[names.index("create_render_target_view")].args[0]["$obj"]]
    img = np.array(rt.raw)
    assert img[..., :3].max() > 200 and np.array_equal(img, out["image"])      # not a blank frame
    # replay up to the clear: the target holds the clear colour only
    clear_id = names.index("clear_render_target_view")
    r2 = replay(back, until=clear_id)
    rt2 = r2.objects[back.events[names.index("create_render_target_view")].args[0]["$obj"]]
    assert (np.array(rt2.raw)[..., :3] == [26, 51, 77]).all()


def test_captured_shaders_carry_their_sources(tmp_path):
    cap = capture(lambda: triangle_frame({}))
    ev = next(e for e in cap.events if e.call == "create_vertex_shader")
    origin = ev.args[0]["$shader"]
    assert origin["entry"] == "main" and "SV_POSITION" in next(iter(origin["files"].values()))


def test_bad_capture_files_are_clear_errors(tmp_path):
    p = tmp_path / "x.hlslcap"
    p.write_bytes(b"not a zip")
    with pytest.raises(CaptureError, match="not an hlslpy capture"):
        Capture.load(p)
    cap = capture(lambda: triangle_frame({}))
    with pytest.raises(CaptureError, match="does not exist"):
        replay(cap, until=10_000)


def test_capture_command_runs_a_script_unchanged(tmp_path, capsys):
    from hlslpy.cli import main
    script = tmp_path / "scene.py"
    script.write_text(
        "import sys\n"
        f"sys.path.insert(0, {str(Path(__file__).resolve().parent)!r})\n"
        "from test_capture import triangle_frame\n"
        "triangle_frame({})\n")
    out = tmp_path / "f.hlslcap"
    assert main(["capture", str(script), "-o", str(out)]) == 0
    assert "events" in capsys.readouterr().out
    cap = Capture.load(out)
    assert any(e.call == "draw" for e in cap.events)


def test_capture_restores_create_device_afterwards():
    import hlslpy.pipeline.context as ctx_mod
    real = ctx_mod.create_device
    capture(lambda: triangle_frame({}))
    assert ctx_mod.create_device is real and hlslpy.create_device is real


def test_trace_pixel_of_a_captured_draw_reproduces_the_rendered_pixel():
    from hlslpy.debug.pixel import trace_pixel
    out: dict = {}
    cap = capture(lambda: triangle_frame(out))
    draw = next(e.id for e in cap.events if e.call == "draw")
    x, y = 32, 30                                   # inside the centred triangle
    assert out["image"][y, x, :3].tolist() != [26, 51, 77]         # covered, not the clear colour
    pt = trace_pixel(cap, draw, x, y)
    assert len(pt.traces) == 1
    tr = pt.traces[0]
    assert [s.line for s in tr.steps if s.kind == "step"] == []   # the PS is a single return
    col = tr.outputs["SV_TARGET"][pt.fragments[0].lane]
    assert np.array_equal((np.clip(col, 0, 1) * 255 + 0.5).astype(np.uint8), out["image"][y, x])
    # a pixel outside the triangle has no invocation
    assert trace_pixel(cap, draw, 1, 40).traces == []
    with pytest.raises(CaptureError, match="not a draw"):
        trace_pixel(cap, 0, x, y)


def test_trace_command_prints_the_annotated_source(tmp_path, capsys):
    from hlslpy.cli import main
    cap = capture(lambda: triangle_frame({}))
    path = tmp_path / "f.hlslcap"
    cap.save(path)
    assert main(["trace", str(path), "--pixel", "32,30"]) == 0
    text = capsys.readouterr().out
    assert "return input.color;" in text and "SV_TARGET" in text
    assert main(["trace", str(path), "--pixel", "32,30", "--json"]) == 0
    import json
    doc = json.loads(capsys.readouterr().out)
    assert doc["fragments"][0]["trace"]["steps"][-2]["kind"] == "return"
    assert main(["trace", str(path), "--pixel", "nope"]) == 2


@pytest.mark.parametrize("target,call,name", [
    ("device", "create_texture2d", "ID3D11Device::CreateTexture2D"),
    ("context", "ia_set_vertex_buffers", "ID3D11DeviceContext::IASetVertexBuffers"),
    ("context", "om_set_render_targets_and_unordered_access_views",
     "ID3D11DeviceContext::OMSetRenderTargetsAndUnorderedAccessViews"),
    ("context", "cs_set_unordered_access_views", "ID3D11DeviceContext::CSSetUnorderedAccessViews"),
    ("context", "draw_indexed_instanced", "ID3D11DeviceContext::DrawIndexedInstanced"),
    ("context", "_restore_contents", "ID3D11DeviceContext::Unmap"),    # what Map ... Unmap wrote
])
def test_events_carry_the_d3d11_method_names(target, call, name):
    from hlslpy.debug.capture import Event
    assert Event(0, target, call, [], {}).name == name
