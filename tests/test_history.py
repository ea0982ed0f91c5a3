"""Pixel history on the book's lessons: every event that touched a pixel, each fragment's
depth/stencil/blend outcome, exact against the replayed frame."""

from __future__ import annotations

import json
from functools import cache

import numpy as np
import pytest

from hlslpy import tutorial as tut
from hlslpy.debug import history as hist
from hlslpy.debug.capture import Capture, CaptureError, capture, replay
from hlslpy.debug.history import pixel_history
from hlslpy.debug.pixel import trace_pixel
from hlslpy.pipeline.formats import Format, decode, encode
from hlslpy.pipeline.output_merger import stencil_update

W, H = 64, 48


@cache
def _lesson(lid: str, w: int = W, h: int = H) -> tuple[Capture, dict[str, np.ndarray]]:
    les = tut.lesson(lid)
    images: dict[str, np.ndarray] = {}
    cap = capture(lambda: images.update(les.render(width=w, height=h, time=1.0 if les.animated else 0.0)))
    return cap, images


def _draws(ph):
    return [ev for ev in ph.events if ev.kind == "draw"]


def _final_rtv0(ph):
    """The back buffer texel after the frame: the last draw's RTV0."""
    last = [t for ev in _draws(ph) for t in ev.texels if t.role == "RTV0"][-1]
    return ph.final()[(last.resource, last.slice)]


@pytest.mark.parametrize("lid", ["2.10", "2.11", "3.3", "4.2", "4.4b", "4.5"])
def test_the_history_final_texels_equal_the_replayed_frame_bit_for_bit(lid):
    cap, _ = _lesson(lid)
    r = replay(cap)
    for x, y in [(W // 2, H // 2), (10, 12), (40, 30)]:
        ph = pixel_history(cap, x, y)
        final = ph.final()
        assert final
        for (oid, sl), texel in final.items():
            tex = r.objects[oid]
            raw = tex.subresources[tex.subresource_index(0, sl)][y, x].tobytes()
            assert raw == texel.raw, f"lesson {lid} pixel ({x}, {y}) resource {oid} slice {sl}"
        # inside a draw each fragment starts from the texel the previous one left
        # (per render-target array slice: 4.4b draws the six cube faces at once)
        for ev in _draws(ph):
            for slot, sl in {(s, f.slice) for f in ev.fragments for s in f.targets}:
                chain = [f.targets[slot] for f in ev.fragments if slot in f.targets and f.slice == sl]
                for a, b in zip(chain, chain[1:], strict=False):
                    assert a.after == b.before
                tex = next(t for t in ev.texels if t.role == f"RTV{slot}" and t.slice == sl)
                assert chain[0].before == tex.before.color and chain[-1].after == tex.after.color


def test_two_faces_of_the_2_10_cube_at_one_pixel_show_the_depth_test_of_each():
    cap, images = _lesson("2.10", 80, 60)
    x, y = 40, 30
    ph = pixel_history(cap, x, y)
    (draw,) = _draws(ph)
    frags = draw.fragments
    assert len(frags) == 2                         # the front face and the face behind it
    near, far = frags
    assert near.primitive != far.primitive
    assert near.outcome == "written" and near.depth.passed and near.depth.write
    assert far.outcome == "depth test failed" and not far.depth.passed
    for f in frags:                                # the comparison really is LESS on these values
        assert f.depth.func == "LESS"
        assert f.depth.passed == (f.depth.fragment < f.depth.stored)
    assert far.depth.stored == near.depth.after == near.depth.fragment
    rendered = images["cube"][y, x]
    assert _final_rtv0(ph).raw[:3] == rendered[:3].tobytes()


def test_the_2_11_quad_shows_blend_inputs_factors_and_the_rendered_result():
    cap, images = _lesson("2.11")
    x, y = W // 2, H // 2
    ph = pixel_history(cap, x, y)
    blended = [f for f in ph.fragments if any(t.blend for t in f.targets.values())]
    assert len(blended) == 1
    f = blended[0]
    t = f.targets[0]
    b = t.blend
    assert (b.src_blend, b.dest_blend, b.op) == ("SRC_ALPHA", "INV_SRC_ALPHA", "ADD")
    src, dest = np.float32(b.src), np.float32(b.dest)
    assert np.array_equal(np.float32(b.src_factor)[:3], np.repeat(src[3], 3))
    assert np.array_equal(np.float32(b.dest_factor)[:3], np.repeat(np.float32(1) - src[3], 3))
    assert b.dest == t.before                      # the destination is the texel before
    # 17.1 in float32: src * SrcBlend + dest * DestBlend
    expect = src[:3] * np.float32(b.src_factor)[:3] + dest[:3] * np.float32(b.dest_factor)[:3]
    assert np.array_equal(np.float32(b.result)[:3], expect)
    stored = encode(Format.R8G8B8A8_UNORM, np.float32(b.result)[None])[0]
    assert tuple(decode(Format.R8G8B8A8_UNORM, stored)) == t.after
    assert stored[:3].tobytes() == images["transparent"][y, x][:3].tobytes()
    assert f.shader_out[0] == b.src                # UNORM range: the shader's output unclamped


def test_stencil_light_volumes_of_4_2_show_the_stencil_test_and_op():
    cap, _ = _lesson("4.2")
    ph = pixel_history(cap, W // 2, H // 2)
    tests = [f for f in ph.fragments if f.stencil is not None]
    assert tests
    ops = {f.stencil.op for f in tests}
    assert ops - {"KEEP"}                          # the volume passes change the stencil
    assert any(not f.stencil.passed for f in tests) and any(f.stencil.passed for f in tests)
    for f in tests:
        st = f.stencil
        assert st.after == int(stencil_update(st.op, st.stored, st.ref, st.write_mask))
        ok = (st.ref & st.read_mask, st.stored & st.read_mask)
        if st.func == "EQUAL":
            assert st.passed == (ok[0] == ok[1])
        if not st.passed:
            assert f.outcome == "stencil test failed"
    # the DSV texel of each event ends where its last fragment left the stencil
    for ev in _draws(ph):
        ds = [t for t in ev.texels if t.role == "DSV"]
        last = [f for f in ev.fragments if f.stencil is not None]
        if ds and last:
            assert ds[0].after.stencil == last[-1].stencil.after


def test_clears_show_up_with_the_cleared_values():
    cap, _ = _lesson("2.10")
    ph = pixel_history(cap, 3, 3)
    clears = [ev for ev in ph.events if ev.kind == "clear"]
    names = [ev.call for ev in clears]
    assert names[:2] == ["clear_render_target_view", "clear_depth_stencil_view"]
    rtv = clears[0].texels[0]
    assert rtv.role == "RTV" and rtv.after.color == (0.0, 0.0, 0.0, 1.0)
    dsv = clears[1].texels[0]
    assert dsv.role == "DSV" and dsv.after.depth == 1.0 and dsv.after.stencil == 0
    assert clears[0].label.startswith("ClearRenderTargetView(#")


def test_the_2_9_ellipse_discard_shows_a_discarded_fragment():
    cap, images = _lesson("2.9")
    inside_rect = (images["rectangle"][..., :3] != images["ellipse"][..., :3]).any(-1)
    y, x = (int(v) for v in np.argwhere(inside_rect)[0])
    ph = pixel_history(cap, x, y)
    rect, ellipse = _draws(ph)
    assert [f.outcome for f in rect.fragments] == ["written"]
    (f,) = ellipse.fragments
    assert f.discarded and f.outcome == "discarded" and not f.survived
    assert f.shader_out == {} and not f.targets[0].written
    assert f.targets[0].before == f.targets[0].after
    assert _final_rtv0(ph).raw[:3] == images["ellipse"][y, x][:3].tobytes()


def test_early_depth_stencil_fragments_of_the_4_5_oit_fill_and_their_uav_texel():
    cap, _ = _lesson("4.5")
    ph = pixel_history(cap, W // 2, H // 2)
    early = [f for f in ph.fragments if f.early_depth_stencil]
    assert early and all(f.depth is not None for f in early)
    heads = [t for ev in _draws(ph) for t in ev.texels if t.role.startswith("UAV")]
    assert any(t.before.raw != t.after.raw for t in heads)     # the head pointer at the pixel


def test_pixel_traces_say_whether_each_fragment_survived_depth_and_stencil():
    cap, _ = _lesson("2.10", 80, 60)
    draw = [e.id for e in cap.events if e.call.startswith("draw")][-1]
    pt = trace_pixel(cap, draw, 40, 30)
    real = [f for f in pt.fragments if f.covered]
    assert [f.survived for f in real] == [True, False]
    assert real[1].outcome.outcome == "depth test failed"
    assert all(f.survived is None for f in pt.fragments if not f.covered)


def test_only_the_pixels_fragments_are_recorded_and_the_capture_replays_once(monkeypatch):
    cap, _ = _lesson("2.11")
    x, y = W // 2, H // 2
    recorded, replays = [], []
    real_merge, real_replay = hist.merge, hist.replay

    def merge(targets, ds, fr, state, **kw):
        if kw.get("record"):
            recorded.append(len(fr))
            assert (fr.x == x).all() and (fr.y == y).all()
        return real_merge(targets, ds, fr, state, **kw)

    def replay_(*a, **kw):
        replays.append(1)
        return real_replay(*a, **kw)

    monkeypatch.setattr(hist, "merge", merge)
    monkeypatch.setattr(hist, "replay", replay_)
    pixel_history(cap, x, y)
    assert replays == [1] and recorded and max(recorded) <= 4


def test_cli_history_table_and_json(tmp_path, capsys):
    from hlslpy.cli import main

    assert main(["history", "2.11", "--pixel", "32,24", "--size", "64x48"]) == 0
    text = capsys.readouterr().out
    for word in ("ClearRenderTargetView", "DrawIndexed(4, 36, 0)", "SRC_ALPHA", "INV_SRC_ALPHA",
                 "depth test failed", "written", "< 1: pass", "→"):
        assert word in text, word
    path = tmp_path / "q.hlslcap"
    assert main(["capture", "2.11", "-o", str(path), "--size", "64x48"]) == 0
    capsys.readouterr()
    assert main(["history", str(path), "--pixel", "32,24", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["pixel"] == [32, 24]
    kinds = [e["kind"] for e in doc["events"]]
    assert kinds[:2] == ["clear", "clear"] and kinds.count("draw") == 2
    frag = doc["events"][-1]["fragments"][0]
    blend = frag["targets"]["0"]["blend"]
    assert blend["src_blend"] == "SRC_ALPHA" and len(blend["result"]) == 4
    assert frag["depth"]["func"] == "LESS" and frag["outcome"] == "written"
    assert frag["draw"] == "DrawIndexed(4, 36, 0)" and frag["event"] == doc["events"][-1]["id"]
    texel = doc["events"][-1]["texels"][0]
    assert texel["role"] == "RTV0" and len(bytes.fromhex(texel["after"]["raw"])) == 4


def test_cli_table_paints_colour_swatches():
    from rich.console import Console

    from hlslpy.debug.history_view import history_table

    cap, images = _lesson("2.11")
    x, y = W // 2, H // 2
    con = Console(record=True, force_terminal=True, color_system="truecolor", width=200)
    con.print(history_table(pixel_history(cap, x, y)))
    ansi = con.export_text(styles=True)
    assert "\x1b[48;2;0;0;0m" in ansi              # the clear colour (0, 0, 0) as a background
    r, g, b = (int(c) for c in images["transparent"][y, x][:3])
    assert f"\x1b[48;2;{r};{g};{b}m" in ansi        # the blended result, as rendered


def test_errors_name_the_pixel_the_event_and_the_argument(capsys):
    from hlslpy.cli import main

    cap, _ = _lesson("2.10")
    with pytest.raises(CaptureError, match=r"pixel \(64, 5\) lies outside every render target .*64x48"):
        pixel_history(cap, 64, 5)
    with pytest.raises(CaptureError, match="pixel x must be a non-negative integer, got -1"):
        pixel_history(cap, -1, 5)
    with pytest.raises(CaptureError, match=r"event 999 does not exist \(the capture has \d+ events"):
        pixel_history(cap, 1, 1, until=999)
    assert main(["history", "2.10", "--pixel", "900,5", "--size", "64x48"]) == 1
    assert "lies outside every render target" in capsys.readouterr().err
    assert main(["history", "2.10", "--pixel", "5", "--size", "64x48"]) == 2
    assert "--pixel '5': expected X,Y" in capsys.readouterr().err
    assert main(["history", "2.10", "--pixel", "1,1", "--size", "64x48", "--event", "999"]) == 1
    assert "event 999 does not exist" in capsys.readouterr().err


def test_cli_trace_says_what_became_of_each_fragment(capsys):
    from hlslpy.cli import main

    assert main(["trace", "2.10", "--pixel", "40,30", "--size", "80x60"]) == 0
    text = capsys.readouterr().out
    assert "— written" in text and "— depth test failed" in text
    assert main(["trace", "2.10", "--pixel", "40,30", "--size", "80x60", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    fates = [f["outcome"]["outcome"] for f in doc["fragments"] if f["covered"]]
    assert fates == ["written", "depth test failed"]


def test_history_until_an_event_matches_the_replay_up_to_it():
    cap, _ = _lesson("4.2")
    x, y = W // 2, H // 2
    full = pixel_history(cap, x, y)
    middle = _draws(full)[len(_draws(full)) // 2].id
    part = pixel_history(cap, x, y, until=middle)
    assert [e.id for e in part.events] == [e.id for e in full.events if e.id <= middle]
    r = replay(cap, until=middle)
    for (oid, sl), texel in part.final().items():
        tex = r.objects[oid]
        assert tex.subresources[tex.subresource_index(0, sl)][y, x].tobytes() == texel.raw
