"""A pixel history as a Rich table (``hlslpy history``): one row per event, one per fragment.

Columns: the event id, what happened (the call, or a fragment's primitive and outcome), the
depth test, the stencil test, the blend, and the colour before and after with swatches.  Under
each fragment, one compact line per UAV access its invocation made (``u2 fragmentsList[32]
store``, ``u1 headBuffer[32, 24] InterlockedExchange(381)`` with the values before → after and
what it returned).  The table only renders a :class:`~hlslpy.debug.history.PixelHistory`; it computes nothing.
"""

from __future__ import annotations

from typing import Any

from rich.table import Table
from rich.text import Text

from .history import FragmentOutcome, HistoryEvent, PixelHistory, TexelChange
from .uav_history import UAVAccess

_OPS = {"NEVER": "never", "LESS": "<", "EQUAL": "==", "LESS_EQUAL": "<=", "GREATER": ">",
        "NOT_EQUAL": "!=", "GREATER_EQUAL": ">=", "ALWAYS": "always"}
_OUTCOME_STYLE = {"written": "green", "passed": "green", "depth test failed": "red",
                  "stencil test failed": "red", "discarded": "yellow", "masked": "yellow"}


def _g(v: Any) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def _vec(v: tuple[Any, ...] | None) -> str:
    return "-" if v is None else "(" + ", ".join(_g(c) for c in v) + ")"


def _swatch(color: tuple[Any, ...] | None) -> Text:
    """Two cells in the colour (RGB clamped to [0, 1]; alpha not shown)."""
    if color is None:
        return Text("  ")
    rgb = []
    for c in color[:3]:
        f = float(c)
        rgb.append(0 if f != f else int(round(min(max(f, 0.0), 1.0) * 255)))
    return Text("  ", style=f"on #{rgb[0]:02x}{rgb[1]:02x}{rgb[2]:02x}")


def _change(before: tuple[Any, ...] | None, after: tuple[Any, ...] | None) -> Text:
    t = Text()
    t.append_text(_swatch(before))
    t.append(f" {_vec(before)} → ")
    t.append_text(_swatch(after))
    t.append(f" {_vec(after)}")
    return t


def _texel_text(t: TexelChange) -> Text:
    if t.after.color is not None:
        out = Text(f"{t.role} ")
        out.append_text(_change(t.before.color, t.after.color))
        return out
    if t.after.depth is not None:
        s = f"{t.role} depth {_g(t.before.depth)} → {_g(t.after.depth)}"
        if t.after.stencil is not None:
            s += f", stencil {t.before.stencil} → {t.after.stencil}"
        return Text(s)
    return Text(f"{t.role} {t.before.raw.hex()} → {t.after.raw.hex()}")


def _depth(f: FragmentOutcome) -> Text:
    d = f.depth
    if d is None:
        return Text("off" if not f.discarded else "")
    ok = "pass" if d.passed else "fail"
    s = f"{_g(d.fragment)} {_OPS.get(d.func, d.func)} {_g(d.stored)}: {ok}"
    if d.write:
        s += ", written"
    return Text(s, style="green" if d.passed else "red")


def _stencil(f: FragmentOutcome) -> Text:
    st = f.stencil
    if st is None:
        return Text("off" if not f.discarded else "")
    ok = "pass" if st.passed else "fail"
    masks = "" if st.read_mask == 0xFF else f" &{st.read_mask:#x}"
    s = (f"ref {st.ref} {_OPS.get(st.func, st.func)} {st.stored}{masks}: {ok}; {st.op} "
         f"→ {st.after}")
    return Text(s, style="green" if st.passed else "red")


def _blend(f: FragmentOutcome) -> Text:
    parts = []
    for slot, t in sorted(f.targets.items()):
        b = t.blend
        if b is None:
            continue
        parts.append(f"RT{slot}: src{_vec(b.src)}·{b.src_blend} {b.op} dest{_vec(b.dest)}·"
                     f"{b.dest_blend} = {_vec(b.result)}")
    return Text("\n".join(parts) if parts else "")


def _fragment_colour(f: FragmentOutcome) -> Text:
    t = Text()
    for k, (slot, tg) in enumerate(sorted(f.targets.items())):
        if k:
            t.append("\n")
        t.append(f"RT{slot} ")
        t.append_text(_change(tg.before, tg.after))
    return t


def _n(v: Any) -> str:
    """A UAV value: words above 2**24 (packed colours, 0xffffffff) in hex, structs by member."""
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} {_n(x)}" for k, x in v.items()) + "}"
    if isinstance(v, list):
        return "(" + ", ".join(_n(x) for x in v) + ")"
    if isinstance(v, int) and not isinstance(v, bool) and v > 0xFFFFFF:
        return f"{v:#x}"
    return _g(v)


def _access(a: UAVAccess) -> tuple[Text, Text]:
    """(what, before → after) of one UAV access."""
    where = f"    u{a.slot} {a.view}"
    if a.kind in ("IncrementCounter", "DecrementCounter"):
        return Text(f"{where}.{a.kind}()", style="cyan"), Text(f"returned {_n(a.returned)}")
    if a.kind == "atomic":
        args = ", ".join(_n(v) for v in (a.compare, a.value) if v is not None)
        what = f"{where}{a.address} Interlocked{a.op}({args})"
    else:
        what = f"{where}{a.address} {a.kind}"
    if a.kind == "Consume":
        return Text(what, style="cyan"), Text(f"read {_n(a.returned)}"
                                              + ("" if a.in_bounds else " (out of bounds)"))
    if not a.in_bounds:
        change = "out of bounds: dropped"
    elif isinstance(a.before, dict) and isinstance(a.after, dict):
        change = ", ".join(f"{k} {_n(b)} → {_n(a.after[k])}" for k, b in a.before.items())
    else:
        change = f"{_n(a.before)} → {_n(a.after)}"
    if a.kind in ("atomic", "Append") and a.returned is not None:
        change += f", returned {_n(a.returned)}"
    return Text(what, style="cyan"), Text(change)


def _event_rows(table: Table, ev: HistoryEvent) -> None:
    texels = Text("\n").join(_texel_text(t) for t in ev.texels)
    table.add_row(str(ev.id), Text(ev.label, style="bold"), "", "", "", texels)
    for f in ev.fragments:
        what = Text(f"  primitive {f.primitive}: ")
        what.append(f.outcome, style=_OUTCOME_STYLE.get(f.outcome, ""))
        if f.early_depth_stencil:
            what.append(" (early depth/stencil)")
        table.add_row("", what, _depth(f), _stencil(f), _blend(f), _fragment_colour(f))
        for a in f.uav:
            w, change = _access(a)
            table.add_row("", w, "", "", "", change)


def history_table(ph: PixelHistory) -> Table:
    """The history of ``ph`` as a table, events in submission order."""
    table = Table(title=f"pixel ({ph.x}, {ph.y})", show_lines=False)
    for name in ("event", "what", "depth test", "stencil", "blend", "before → after"):
        table.add_column(name)
    for ev in ph.events:
        _event_rows(table, ev)
    return table
