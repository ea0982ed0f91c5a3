"""Turn generated source into a callable module: sealed execution and a compile cache.

The module runs in a namespace that holds only the runtime (``R`` core, ``O`` operators, ``I``
intrinsics) and an empty ``__builtins__``: generated code cannot reach ``open``, ``import``,
``getattr`` or any other Python builtin, whatever the shader's identifiers are.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from types import MappingProxyType, SimpleNamespace
from typing import Any

from ..runtime import core, intrinsics, ops
from .emit import Emitter


def _public(mod: Any, extra: tuple[str, ...] = ()) -> SimpleNamespace:
    names = getattr(mod, "__all__", None) or [n for n in dir(mod) if not n.startswith("_")]
    ns = {}
    for n in list(names) + list(extra):
        v = getattr(mod, n, None)
        if v is None or isinstance(v, type(core)):
            continue
        ns[n] = v
    return SimpleNamespace(**ns)


_CORE_NAMES = ("Context", "m_and", "m_andnot", "m_or", "live", "active", "zeros",
               "lanes", "put", "put_agg", "copy", "swz", "sswz", "put_swz", "mswz", "put_mswz", "index",
               "put_index", "own", "vindex", "put_vindex", "mrow", "put_mrow", "build", "stack", "cast_struct",
               "loop_limit", "runtime_error", "discard", "clip_mask", "INF", "NAN", "scalar", "split",
               "first", "select_agg", "compactor", "gs_alloc", "gs_read", "gs_index", "gs_store",
               "gs_put", "gs_atomic")


def runtime_namespace() -> dict[str, Any]:
    """The only names generated code can see."""
    from ..runtime.resources import texel

    r = SimpleNamespace(**{n: getattr(core, n) for n in _CORE_NAMES}, texel=texel)
    return {"__builtins__": MappingProxyType({}), "R": r, "O": _public(ops),
            "I": SimpleNamespace(**intrinsics.INTRINSICS)}


@dataclass
class ShaderModule:
    """The generated Python for one shader: source, statement spans and the live functions."""

    source: str
    spans: list[Any]
    line_marks: list[tuple[int, Any]]
    namespace: dict[str, Any]
    entry_name: str
    symbols: dict[int, Any]
    functions: dict[int, Any]

    @property
    def entry(self) -> Any:
        return self.namespace[self.entry_name]

    def init_globals(self, c: Any, g: dict[str, Any]) -> None:
        self.namespace["init_globals"](c, g)


def build_module(program: Any, *, trace: bool = False) -> ShaderModule:
    em = Emitter(program, trace=trace)
    src = em.module()
    ns = runtime_namespace()
    code = compile(src, f"<hlslpy {program.entry.name} {program.profile}{' traced' if trace else ''}>", "exec")
    exec(code, ns)  # noqa: S102 - sealed: only the runtime in the namespace, no builtins
    funcs = {i + 1: f for i, f in enumerate(program.functions)}
    return ShaderModule(src, em.spans, em.line_marks, ns, em.fname(program.entry), em.symbols, funcs)


_CACHE: dict[tuple[Any, ...], ShaderModule] = {}


def cache_key(source_hash: str, entry: str, profile: str, defines: Any, trace: bool) -> tuple[Any, ...]:
    return (source_hash, entry, profile, tuple(sorted((defines or {}).items())), trace)


def source_hash(*texts: str) -> str:
    h = hashlib.sha256()
    for t in texts:
        h.update(t.encode("utf-8", "surrogatepass"))
        h.update(b"\0")
    return h.hexdigest()


def cached_module(key: tuple[Any, ...], program: Any, *, trace: bool) -> ShaderModule:
    mod = _CACHE.get(key)
    if mod is None:
        mod = build_module(program, trace=trace)
        if len(_CACHE) > 256:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = mod
    return mod
