"""Optional dependencies of the export: imported at the edge, with a one-line error when missing."""

from __future__ import annotations

import importlib
from types import ModuleType

from ..errors import SemanticMapError

__all__ = ["MissingExtraError", "require_extra"]


class MissingExtraError(SemanticMapError):
    """An optional dependency (an extra of the package) is not installed."""


def require_extra(module: str, extra: str, feature: str) -> ModuleType:
    """Import ``module``, or raise :class:`MissingExtraError` naming ``feature`` and the ``extra`` to install."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtraError(
            f"{feature} needs the {extra} extra: pip install 'semantic-map[{extra}]'"
        ) from None
