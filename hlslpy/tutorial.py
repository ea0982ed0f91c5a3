"""The book as runnable lessons: the registry (tutorials/lessons.json) and the lesson runner.

A lesson is a folder with ``lesson.md`` (the text) and ``scene.py`` (the book's C++ set-up
translated line by line to hlslpy's Device/DeviceContext API).  ``scene.py`` defines::

    def render(lesson: Lesson, *, width: int, height: int, time: float) -> dict[str, ndarray]

returning named RGBA8 images (H, W, 4) — one per picture the lesson shows.  ``hlslpy tutorial
run`` writes them as PNG files; the test suite compares them with ``golden/*.png``.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

ROOT = Path(__file__).resolve().parent.parent / "tutorials"
LISTINGS = ROOT / "book" / "listings"

#: the size golden images are rendered at (small, so the suite stays fast); a lesson whose
#: picture has details thinner than a pixel there names a larger ``golden_size`` in lessons.json
GOLDEN_SIZE = (160, 120)


class TutorialError(ValueError):
    """An unknown lesson id, a lesson without a scene, a bad size... (says what exists)."""


@dataclass
class Lesson:
    """One entry of tutorials/lessons.json, with helpers its scene script uses."""

    id: str
    chapter: int
    title: str
    folder: Path
    listings: list[str]
    fixed: list[str] = field(default_factory=list)
    figures: list[str] = field(default_factory=list)
    animated: bool = False
    visible: str = ""
    golden_size: tuple[int, int] = GOLDEN_SIZE

    def listing(self, name: str) -> Path:
        """A book listing by catalog id or file name (tutorials/book/listings, unchanged)."""
        p = LISTINGS / (name if name.endswith(".hlsl") else name + ".hlsl")
        if not p.is_file():
            raise TutorialError(f"lesson {self.id}: no listing {name!r} in {LISTINGS}")
        return p

    def fixed_listing(self, name: str) -> Path:
        """A corrected copy (``*.fixed.hlsl``) next to the lessons of the chapter."""
        for p in (self.folder / name, self.folder.parent / name):
            if p.is_file():
                return p
        raise TutorialError(f"lesson {self.id}: no corrected copy {name!r} next to the lesson")

    def book_mistakes(self) -> list[str]:
        """What the compiler says about the book's listings this lesson replaces with corrected
        copies: the live diagnostics of a complete listing, or, for a fragment (which needs the
        context its lesson gives), the diagnostics recorded in the copy's header."""
        from .lang.diagnostics import CompileError
        from .shader import compile as compile_shader

        catalog = {Path(e["file"]).name: e for e in
                   json.loads((ROOT / "book" / "catalog.json").read_text(encoding="utf-8"))}
        out: list[str] = []
        for fixed in self.fixed:
            original = fixed.replace(".fixed.hlsl", ".hlsl")
            entry = catalog.get(original, {})
            path = (LISTINGS / original).relative_to(ROOT.parent)
            if entry.get("complete"):
                try:
                    compile_shader(ROOT.parent / path, entry=entry.get("entry") or "main",
                                   profile=entry.get("profile"), filename=str(path))
                    continue
                except CompileError as e:
                    out.append(f"{path} (as printed in the book):")
                    out.extend(d.header() for d in e.diagnostics if d.is_error)
            else:
                header = []
                try:
                    lines = self.fixed_listing(fixed).read_text(encoding="utf-8").splitlines()
                except TutorialError:
                    continue
                for line in lines:
                    if not line.startswith("//"):
                        break
                    header.append(line[2:].strip())
                out.append(f"{path} (a fragment; its corrected copy {fixed} says):")
                out.extend("  " + h for h in header if h)
            out.append(f"-> this lesson uses the corrected copy {fixed}")
        return out

    def helper(self, name: str) -> Any:
        """A chapter's helper module (``<chapter folder>/<name>.py``: set-up several lessons of the
        chapter share, e.g. the G-buffer pass of Chapter 4), loaded once per process."""
        path = self.folder.parent / f"{name}.py"
        key = f"hlslpy_chapter{self.chapter}_{name}"
        if key not in _HELPERS:
            if not path.is_file():
                raise TutorialError(f"lesson {self.id}: no helper module {path}")
            spec = importlib.util.spec_from_file_location(key, path)
            assert spec is not None and spec.loader is not None
            mod = importlib.util.module_from_spec(spec)
            sys.modules[key] = mod                     # dataclasses look their module up there
            try:
                spec.loader.exec_module(mod)
            except BaseException:
                del sys.modules[key]
                raise
            _HELPERS[key] = mod
        return _HELPERS[key]

    def scene_module(self) -> Any:
        """The lesson's ``scene.py`` as a fresh module (another lesson may reuse its passes)."""
        if not self.has_scene:
            raise TutorialError(f"lesson {self.id} ({self.title}) has no scene script yet ({self.scene_path})")
        spec = importlib.util.spec_from_file_location(f"hlslpy_lesson_{self.id.replace('.', '_')}", self.scene_path)
        assert spec is not None and spec.loader is not None
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod

    @property
    def variants_path(self) -> Path:
        return self.folder / "variants.json"

    def variant_names(self) -> list[str]:
        """The lesson's variants of book listings (``variants.json``), in the file's order."""
        if not self.variants_path.is_file():
            return []
        return list(_read_variants(self.variants_path))

    def variant(self, name: str) -> Variant:
        """A book listing with the lesson's recorded edits applied (see :func:`apply_edits`):
        the listing's text stays in one place, the lesson keeps only what it changes.  ``base`` is
        a catalog id, a corrected copy (``*.fixed.hlsl``) or ``LESSON:VARIANT``, another lesson's
        variant as it runs."""
        specs = _read_variants(self.variants_path) if self.variants_path.is_file() else {}
        if name not in specs:
            raise TutorialError(f"lesson {self.id}: no variant {name!r} in {self.variants_path}"
                                + (f"; it has {', '.join(specs)}" if specs else ""))
        spec = specs[name]
        base = str(spec.get("base", ""))
        if ":" in base:                                # "4.2:NAME": another lesson's variant, as it runs
            other = lesson(base.split(":", 1)[0]).variant(base.split(":", 1)[1])
            base_path, base_text = ROOT.parent / other.path, other.text
        else:
            base_path = self.fixed_listing(base) if base.endswith(".fixed.hlsl") else self.listing(base)
            base_text = base_path.read_text(encoding="utf-8")
        where = f"{self.variants_path.relative_to(ROOT.parent)}: variant {name!r}"
        text = apply_edits(base_text, spec.get("edits", []), where=where, base=base_path.relative_to(ROOT.parent),
                           listing=lambda n: self.fixed_listing(n) if n.endswith(".fixed.hlsl") else self.listing(n))
        why = spec.get("why", "")
        return Variant(name, (self.folder / name).relative_to(ROOT.parent), base_path, text,
                       " ".join(why) if isinstance(why, list) else str(why))

    def compile_variant(self, name: str, **options: Any) -> Any:
        """Compile a variant under its own name (diagnostics and traces show the edited text's
        lines as ``<lesson folder>/<name>``)."""
        from .shader import compile as compile_shader

        v = self.variant(name)
        # the variant's #include lines are relative to the lesson folder, wherever hlslpy runs
        dirs = [str(ROOT.parent / v.path.parent), *options.pop("include_dirs", ())]
        return compile_shader(v.text, filename=str(v.path), include_dirs=dirs, **options)

    @property
    def text_path(self) -> Path:
        return self.folder / "lesson.md"

    @property
    def scene_path(self) -> Path:
        return self.folder / "scene.py"

    @property
    def has_scene(self) -> bool:
        return self.scene_path.is_file()

    def render(self, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
        """Run the lesson's scene script and return its images (name -> RGBA8 (H, W, 4))."""
        fn = _scene_function(self)
        images = fn(self, width=width, height=height, time=time)
        out = {}
        for name, img in images.items():
            a = np.asarray(img)
            if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] != 4:
                raise TutorialError(f"lesson {self.id}: image {name!r} is not RGBA8 (H, W, 4): {a.dtype} {a.shape}")
            out[name] = a
        return out


_HELPERS: dict[str, Any] = {}


@dataclass(frozen=True)
class Variant:
    """A book listing as a lesson runs it: ``text`` is ``base`` with the recorded edits applied;
    ``path`` is the name it compiles under (relative to the repository)."""

    name: str
    path: Path
    base: Path
    text: str
    why: str


def _read_variants(path: Path) -> dict[str, dict[str, Any]]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise TutorialError(f"{path}({e.lineno},{e.colno}): {e.msg}") from None
    if not isinstance(data, dict):
        raise TutorialError(f"{path}: expected an object {{variant name: {{base, why, edits}}}}")
    return data


_EDIT_KINDS = ("replace", "insert_before", "insert_after", "delete", "replace_lines")


def apply_edits(text: str, edits: list[dict[str, Any]], *, where: str, base: Path | str,
                listing: Callable[[str], Path] | None = None) -> str:
    """Apply a lesson's edits to a listing, in order.  Each edit names an ``at`` anchor: text
    that must stand on exactly one line of the listing as edited so far (so an edit cannot
    silently land somewhere else when the text around it changes), and one action:

    * ``"replace": "new"`` - the anchor's text on its line becomes ``new`` (the line count is kept
      unless ``new`` has line breaks);
    * ``"insert_before"`` / ``"insert_after"``: a list of lines, or ``{"listing": ID, "lines":
      [first, last]}`` - those lines of another book listing, verbatim;
    * ``"delete": true`` - the anchor's line goes;
    * ``"replace_lines"`` (lines as for ``insert_*``) with ``"until": TEXT`` - the anchor's line and
      the lines after it, up to the first one holding TEXT (which stays), are replaced.

    ``{"listing": ID, ...}`` may also name a corrected copy (``*.fixed.hlsl``).

    Errors name the variant, the edit's number and what the listing holds instead."""
    lines = text.split("\n")
    for k, edit in enumerate(edits, 1):
        here = f"{where}: edit {k}"
        anchor = edit.get("at")
        kinds = [kind for kind in _EDIT_KINDS if kind in edit]
        if not isinstance(anchor, str) or not anchor or len(kinds) != 1:
            raise TutorialError(f"{here}: expected {{\"at\": ANCHOR, and one of {', '.join(_EDIT_KINDS)}}}")
        hits = [i for i, line in enumerate(lines) if anchor in line]
        if len(hits) != 1:
            found = "is not" if not hits else f"stands on lines {', '.join(str(i + 1) for i in hits)} of"
            raise TutorialError(f"{here}: the anchor {anchor!r} {found} {base} (as edited so far); an anchor "
                                "must name exactly one line - quote more of it")
        i, kind, value = hits[0], kinds[0], edit[kinds[0]]
        if kind == "replace":
            lines[i:i + 1] = lines[i].replace(anchor, str(value)).split("\n")
        elif kind == "delete":
            del lines[i]
        elif kind == "replace_lines":
            until = edit.get("until")
            end = next((k for k in range(i + 1, len(lines)) if isinstance(until, str) and until in lines[k]), None)
            if end is None:
                raise TutorialError(f"{here}: 'until' {until!r} stands on no line after the anchor {anchor!r} in {base}")
            lines[i:end] = _edit_lines(value, here, listing)
        else:
            new = _edit_lines(value, here, listing)
            lines[i + (kind == "insert_after"):i + (kind == "insert_after")] = new
    return "\n".join(lines)


def _edit_lines(value: Any, where: str, listing: Callable[[str], Path] | None) -> list[str]:
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return list(value)
    if isinstance(value, dict) and listing is not None and "listing" in value:
        src = listing(str(value["listing"])).read_text(encoding="utf-8").split("\n")
        first, last = (int(n) for n in value.get("lines", (1, len(src))))
        if not 1 <= first <= last <= len(src):
            raise TutorialError(f"{where}: lines {first}-{last} of {value['listing']}: it has {len(src)} lines")
        return src[first - 1:last]
    raise TutorialError(f"{where}: the lines to insert must be a list of strings or "
                        "{\"listing\": ID, \"lines\": [FIRST, LAST]}")


def _scene_function(lesson: Lesson) -> Callable[..., dict[str, Any]]:
    mod = lesson.scene_module()
    fn = getattr(mod, "render", None)
    if not callable(fn):
        raise TutorialError(f"{lesson.scene_path} defines no render(lesson, *, width, height, time)")
    return fn


def lessons() -> list[Lesson]:
    """Every lesson, in book order."""
    data = json.loads((ROOT / "lessons.json").read_text(encoding="utf-8"))
    out = []
    for d in data:
        out.append(Lesson(d["id"], int(d["chapter"]), d["title"], ROOT.parent / d["folder"], list(d["listings"]),
                          list(d.get("fixed", [])), list(d.get("figures", [])), bool(d.get("animated", False)),
                          d.get("visible", ""), tuple(d.get("golden_size", GOLDEN_SIZE))))
    return out


def lesson(lesson_id: str) -> Lesson:
    for les in lessons():
        if les.id.lower() == str(lesson_id).lower():
            return les
    ids = ", ".join(x.id for x in lessons())
    raise TutorialError(f"no lesson {lesson_id!r}; the lessons are: {ids}")


def chapters() -> Iterator[tuple[int, list[Lesson]]]:
    by: dict[int, list[Lesson]] = {}
    for les in lessons():
        by.setdefault(les.chapter, []).append(les)
    yield from sorted(by.items())


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise TutorialError(f"--size {text!r}: expected WIDTHxHEIGHT, e.g. 800x600") from None
    if not (8 <= w <= 8192 and 8 <= h <= 8192):
        raise TutorialError(f"--size {text!r}: width and height must be between 8 and 8192")
    return w, h


class Window(NamedTuple):
    device: Any
    context: Any
    back_buffer: Any
    target: Any
    depth_stencil: Any


def create_window(width: int, height: int) -> Window:
    """The window every example of the book starts with (D3D::Initialize, Sect. 2.2 / App. 1): the
    device, an R8G8B8A8_UNORM back buffer and its render target view, a D24_UNORM_S8_UINT depth
    buffer and its view, both bound (OMSetRenderTargets), and the full-window viewport."""
    import hlslpy
    from hlslpy.pipeline.clip import Viewport
    from hlslpy.pipeline.resources import Texture2DDesc

    device, context = hlslpy.create_device()
    back_buffer = device.create_texture2d(Texture2DDesc(width, height, 1, 1, "DXGI_FORMAT_R8G8B8A8_UNORM",
                                                        bind_flags="D3D11_BIND_RENDER_TARGET"))
    target = device.create_render_target_view(back_buffer)
    depth = device.create_texture2d(Texture2DDesc(width, height, 1, 1, "DXGI_FORMAT_D24_UNORM_S8_UINT",
                                                  bind_flags="D3D11_BIND_DEPTH_STENCIL"))
    depth_stencil = device.create_depth_stencil_view(depth)
    context.om_set_render_targets([target], depth_stencil)
    context.rs_set_viewports([Viewport(0, 0, width, height, 0.0, 1.0)])
    return Window(device, context, back_buffer, target, depth_stencil)


def save_png(img: np.ndarray, path: Path) -> None:
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(img, "RGBA").save(path)


def save_gif(frames: list[np.ndarray], path: Path, fps: float) -> None:
    """An animated GIF of RGBA8 frames, looping forever.  One palette for the whole sequence
    (median cut over all frames, Floyd-Steinberg dithering), so the bytes depend only on the
    pixels and the colours do not flicker from frame to frame; GIF delays are in 10 ms units."""
    from PIL import Image

    if not frames:
        raise TutorialError(f"{path}: no frames to write")
    path.parent.mkdir(parents=True, exist_ok=True)
    rgb = [Image.fromarray(np.ascontiguousarray(f[..., :3]), "RGB") for f in frames]
    strip = Image.new("RGB", (rgb[0].width, rgb[0].height * len(rgb)))
    for k, im in enumerate(rgb):
        strip.paste(im, (0, k * im.height))
    palette = strip.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    paletted = [im.quantize(palette=palette, dither=Image.Dither.FLOYDSTEINBERG) for im in rgb]
    delay = max(2, round(100.0 / fps)) * 10
    paletted[0].save(path, save_all=True, append_images=paletted[1:], duration=delay, loop=0,
                     optimize=False, disposal=1)


def rgba8(view_or_texture: Any) -> np.ndarray:
    """A render target as the screen shows it, RGBA8: the stored bytes for 8-bit UNORM formats,
    otherwise the decoded values clamped to [0, 1]; alpha 255, because presenting a back buffer
    ignores its alpha (the values stay in the target for the passes that read them)."""
    img = _rgba8(view_or_texture)
    img[..., 3] = 255
    return img


def _rgba8(view_or_texture: Any) -> np.ndarray:
    tex = getattr(view_or_texture, "resource", view_or_texture)
    fmt = getattr(tex, "format", None)
    name = getattr(fmt, "name", "")
    if name in ("R8G8B8A8_UNORM", "R8G8B8A8_UNORM_SRGB"):
        raw = np.asarray(tex.raw_subresource(0, 0))
        return np.array(raw.reshape(raw.shape[0], raw.shape[1], 4))
    if name in ("B8G8R8A8_UNORM", "B8G8R8A8_UNORM_SRGB"):
        raw = np.asarray(tex.raw_subresource(0, 0))
        return np.array(raw.reshape(raw.shape[0], raw.shape[1], 4)[..., [2, 1, 0, 3]])
    v = np.nan_to_num(np.asarray(view_or_texture.to_numpy(), np.float64), nan=0.0)
    if v.ndim == 2:
        v = np.stack([v, v, v, np.ones_like(v)], -1)
    return (np.clip(v, 0, 1) * 255 + 0.5).astype(np.uint8)
