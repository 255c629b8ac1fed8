"""PyYAML's errors in one line: ``file:line:column`` and the problem (PyYAML's own report takes ~7)."""

from __future__ import annotations

from typing import Any

__all__ = ["yaml_error_source", "yaml_problem"]


def _mark(exc: Any) -> Any:
    return getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)


def yaml_error_source(path: str, exc: BaseException) -> str:
    """``path:line:column`` of the error (1-based), or ``path`` when PyYAML gives no position."""
    mark = _mark(exc)
    return f"{path}:{mark.line + 1}:{mark.column + 1}" if mark is not None else path


def yaml_problem(exc: BaseException) -> str:
    """The problem of a YAML error in one line, e.g. ``expected ',' or ']', but got ':' (while parsing a
    flow sequence that starts at line 3 column 6)``."""
    problem = getattr(exc, "problem", None)
    if problem is None:
        return " ".join(str(exc).split())
    context, cmark = getattr(exc, "context", None), getattr(exc, "context_mark", None)
    if context and cmark is not None:
        return f"{problem} ({context} that starts at line {cmark.line + 1} column {cmark.column + 1})"
    return f"{problem} ({context})" if context else str(problem)
