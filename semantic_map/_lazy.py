"""Lazy re-exports for package ``__init__`` modules (PEP 562 module ``__getattr__``).

A package lists its public names once, as imports inside ``if TYPE_CHECKING:`` where type checkers and
readers see them; :func:`attach` reads that block from the package's source and imports each name on first
use. So ``import semantic_map`` (and the command line, which imports it) loads no scikit-learn, scipy or
numpy until a name that needs them is used. The standard library has no such helper and the
``lazy_loader`` package (which parses a ``.pyi`` stub the same way) is not a dependency of ours.
"""

from __future__ import annotations

import ast
import importlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["attach", "exported_names"]


def exported_names(init_file: str | Path) -> dict[str, str]:
    """Each name imported in the ``if TYPE_CHECKING:`` block of ``init_file`` → its relative module."""
    tree = ast.parse(Path(init_file).read_text(encoding="utf-8"))
    exports: dict[str, str] = {}
    for node in tree.body:
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
            for stmt in node.body:
                if isinstance(stmt, ast.ImportFrom):
                    module = "." * stmt.level + (stmt.module or "")
                    exports.update({alias.asname or alias.name: module for alias in stmt.names})
    return exports


def attach(package: str, init_file: str) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of ``package``, importing its exported names on first use.

    An attribute that is no exported name but a subpackage or module (``semantic_map.web``) is imported too,
    as ``import semantic_map`` followed by ``semantic_map.web.X`` expects.
    """
    exports = exported_names(init_file)
    namespace = vars(importlib.import_module(package))
    for name, module in exports.items():
        if module == f".{name}":  # importing submodule ``name`` would bind the module over the export: load now
            namespace[name] = getattr(importlib.import_module(module, package), name)

    def getattr_(name: str) -> Any:
        module = exports.get(name)
        if module is None:
            try:
                return importlib.import_module(f".{name}", package)
            except ModuleNotFoundError as exc:
                if exc.name != f"{package}.{name}":
                    raise
                raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(importlib.import_module(module, package), name)
        namespace[name] = value  # later lookups skip __getattr__
        return value

    def dir_() -> list[str]:
        return sorted({*namespace, *exports})

    return getattr_, dir_
