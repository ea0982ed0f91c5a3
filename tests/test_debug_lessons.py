"""The debugger engine on the book's lessons: captures replay bit-identically, pixel traces
reproduce the rendered pixel."""

from __future__ import annotations

import numpy as np
import pytest

from hlslpy import tutorial as tut
from hlslpy.debug.capture import Capture, capture, replay
from hlslpy.debug.pixel import trace_pixel
from hlslpy.pipeline.resources import Texture2D

LESSONS = [les for les in tut.lessons() if les.has_scene]


def _textures(objs):
    return {i: o for i, o in objs if isinstance(o, Texture2D)}


@pytest.mark.parametrize("les", LESSONS, ids=[les.id for les in LESSONS])
def test_capture_save_load_replay_gives_identical_targets(les, tmp_path):
    w, h = 64, 48
    cap = capture(lambda: les.render(width=w, height=h, time=1.0 if les.animated else 0.0))
    assert cap.events, f"lesson {les.id} made no device calls"
    path = tmp_path / "lesson.hlslcap"
    cap.save(path)
    back = Capture.load(path)
    r = replay(back)
    original = _textures(enumerate(cap._objects))
    assert original
    for oid, tex in original.items():
        if oid in r.objects:
            assert np.array_equal(np.asarray(r.objects[oid].raw), np.asarray(tex.raw)), \
                f"lesson {les.id}: texture object {oid} differs after replay"


def test_tracing_a_pixel_of_the_phong_sphere_reproduces_the_rendered_pixel():
    les = tut.lesson("3.3")
    w, h = 80, 60
    images: dict = {}
    cap = capture(lambda: images.update(les.render(width=w, height=h)))
    draws = [e.id for e in cap.events if e.call.startswith("draw")]
    x, y = w // 2 - 8, h // 2 - 8                    # on the sphere, near the highlight
    traced = None
    for d in draws:
        pt = trace_pixel(cap, d, x, y)
        if pt.traces:
            traced = pt
    assert traced is not None
    f = [fr for fr in traced.fragments if fr.trace is not None][-1]
    tr = f.trace
    lines = [s.line for s in tr.steps if s.kind == "step"]
    assert len(lines) >= 8                           # the Blinn-Phong statements ran
    col = np.asarray(tr.outputs["SV_TARGET"])[f.lane]
    expect = next(iter(images.values()))[y, x]
    got = (np.clip(col, 0, 1) * 255 + 0.5).astype(np.uint8)
    assert np.array_equal(got[:3], expect[:3])       # bit for bit after the UNORM write
    n_l = tr.evaluate(tr.run_to_line(21) or len(tr.steps) - 1, "dot(N, L)")
    assert np.asarray(n_l).shape[0] == 4


def test_discard_of_the_2_9_ellipse_shows_as_a_discard_step():
    les = tut.lesson("2.9")
    w, h = 64, 48
    cap = capture(lambda: les.render(width=w, height=h, time=0.0))
    draws = [e.id for e in cap.events if e.call.startswith("draw")]
    images = les.render(width=w, height=h, time=0.0)
    inside_rect = (images["rectangle"][..., :3] != images["ellipse"][..., :3]).any(-1)
    y, x = np.argwhere(inside_rect)[0]               # on the rectangle, outside the ellipse
    found = False
    for d in draws:
        pt = trace_pixel(cap, d, int(x), int(y))
        for fr in pt.fragments:
            if fr.trace is not None and any(s.kind == "discard" and s.active[fr.lane] for s in fr.trace.steps):
                found = True
    assert found


def test_cli_captures_and_traces_a_lesson_named_by_its_id(tmp_path, capsys):
    """A lesson's scene.py only defines render(): `hlslpy trace 3.3` renders it as
    `hlslpy tutorial run` does and traces the last draw."""
    import json

    from hlslpy.cli import main

    out = tmp_path / "l.hlslcap"
    assert main(["capture", "2.9", "-o", str(out), "--size", "64x48"]) == 0
    assert Capture.load(out).events
    capsys.readouterr()
    assert main(["trace", "3.3", "--pixel", "32,22", "--size", "80x60", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    traced = [f for f in doc["fragments"] if f["trace"] is not None]
    assert traced and traced[0]["trace"]["steps"]


def test_cli_names_an_unknown_lesson_and_lists_the_lessons(capsys):
    from hlslpy.cli import main

    assert main(["trace", "9.9", "--pixel", "1,1"]) == 1
    assert "no lesson '9.9'; the lessons are: 2.6" in capsys.readouterr().err
    assert main(["capture", "missing.py", "-o", "x.hlslcap"]) == 1
    assert "no such script: missing.py" in capsys.readouterr().err


def test_a_trace_through_the_oit_resolve_shows_the_insertion_sorts_iterations():
    """Appendix 9's resolve at a pixel where the three squares of lesson 4.5 overlap: the
    list walk reads three nodes, the sort's `for k` runs its 15 iterations and its `while`
    moves nodes, the sorted depths are far to near, and the traced colour is what the pipeline
    blended into the pixel."""
    les = tut.lesson("4.5")
    w, h = 80, 60
    images: dict = {}
    cap = capture(lambda: images.update(les.render(width=w, height=h)))
    resolve = [e.id for e in cap.events if e.call.startswith("draw")][-1]
    x, y = w // 2, h // 2
    pt = trace_pixel(cap, resolve, x, y)
    f = next(fr for fr in pt.fragments if fr.covered and fr.trace is not None)
    tr, lane = f.trace, f.lane
    sort_steps = [s for s in tr.steps if s.function == "insertionSort" and s.active[lane]]
    src = tr.shader.sources

    def on(text: str) -> list:
        return [s for s in sort_steps if text in (src.line(s.span.file, s.span.line) or "")]

    # the list walk: three nodes read (one per square), then `index` is 0xffffffff
    assert len(on("counter++")) == 3
    # for (int k = 1; k < MAX_FRAGMENTS; k++): iterations 1..15, in order
    ks = [s.iteration for s in on("for (int k = 1") if s.kind == "iteration"]
    assert ks == list(range(1, 16))
    # the while loop runs and moves nodes: sortedFragments[j] = sortedFragments[j - 1]
    assert [s for s in on("while (sortedFragments[j - 1].depth < t.depth)") if s.kind == "iteration"]
    moves = on("sortedFragments[j] = sortedFragments[j - 1];")
    assert moves and all(wr.name == "sortedFragments" for s in moves for wr in s.writes)
    # after the sort (the last step in insertionSort) the three depths are far to near
    last = sort_steps[-1].index
    d = [float(np.asarray(tr.evaluate(last, f"sortedFragments[{i}].depth"))[lane]) for i in range(3)]
    assert d[0] >= d[1] >= d[2] > 0 and d[0] > d[2]
    # the traced output is the colour the output merger blended (ONE / SRC_ALPHA) over the scene
    out = np.asarray(tr.outputs["SV_TARGET0"])[lane]
    assert f.outcome is not None and f.outcome.outcome == "written"
    blend = f.outcome.targets[0].blend
    assert blend is not None and np.allclose(blend.src, np.clip(out, 0, 1), atol=0, rtol=0)
    final = images["oit"][y, x]
    assert np.array_equal((np.asarray(f.outcome.targets[0].after[:3]) * 255 + 0.5).astype(np.uint8), final[:3])
