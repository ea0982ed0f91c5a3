"""Which entry-point inputs a checked shader can read (fxc's "Used" column of a signature).

The pipeline skips the work for inputs the code never touches (a pixel shader that samples
with ``input.tex`` only does not need ``input.color`` interpolated).  The answer is
conservative: any mention of an input other than a field access — passing the whole struct to
a function, assigning to it, returning it — counts as reading all of it, and writes count as
reads.  Only the entry function's body can name its parameters, so that body is all there is
to look at.
"""

from __future__ import annotations

from . import ast
from .check import Program, SignatureElement


def read_paths(program: Program) -> set[tuple[str, ...]]:
    """The parameter paths the entry body mentions: ``("input", "tex")`` for ``input.tex.x``,
    ``("input",)`` when the whole ``input`` is used."""
    fn = program.entry.decl
    params = {id(p.symbol): p.name for p in fn.params if p.symbol is not None}
    out: set[tuple[str, ...]] = set()
    if fn.body is not None:
        _collect(fn.body, params, out)
    return out


def is_read(elem: SignatureElement, paths: set[tuple[str, ...]]) -> bool:
    """Whether a signature element lies on (or contains) one of ``paths``."""
    p = tuple(elem.path)
    return any(q[:len(p)] == p or p[:len(q)] == q for q in paths)


def _collect(node: ast.Node, params: dict[int, str], out: set[tuple[str, ...]]) -> None:
    stack = [node]
    while stack:
        n = stack.pop()
        if isinstance(n, ast.Member) and n.kind == "field":
            chain = []
            inner: ast.Node = n
            while isinstance(inner, ast.Member) and inner.kind == "field":
                chain.append(inner.name)
                inner = inner.object
            if isinstance(inner, ast.Name) and id(inner.symbol) in params:
                out.add((params[id(inner.symbol)], *reversed(chain)))
            else:
                stack.append(inner)
            continue
        if isinstance(n, ast.Name):
            if id(n.symbol) in params:
                out.add((params[id(n.symbol)],))
            continue
        stack.extend(n.children())
