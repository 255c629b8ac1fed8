"""The optional extras: which installed distribution each brings, and the one error when one is missing.

``pip install semantic-map`` is the mapping core (numpy, scipy, scikit-learn, networkx, pyyaml). The edges
that need more import it when they run, and a missing one becomes :class:`MissingExtraError` with the
install line: ``'replay' needs the ros extra: pip install 'semantic-map[ros]'``. The CLI prints that as its
one ``error:`` line (exit 2); the API raises it (an ``ImportError`` too).
"""

from __future__ import annotations

import importlib
import importlib.util
from enum import Enum
from types import ModuleType

from .errors import MissingExtraError

__all__ = ["Extra", "MissingExtraError", "extra_for_import_error", "import_extra", "missing_extra", "require"]


class Extra(Enum):
    """An optional extra of the distribution (``pip install 'semantic-map[<value>]'``)."""

    ROS = "ros"
    SIM = "sim"
    PERCEPTION = "perception"
    FLEET = "fleet"
    VIZ = "viz"
    GRAPH = "graph"
    LIVE = "live"


MODULES: dict[Extra, tuple[str, ...]] = {
    Extra.ROS: ("rosbags",),
    Extra.SIM: ("mujoco",),
    Extra.PERCEPTION: ("open3d",),
    Extra.FLEET: ("dask", "distributed"),
    Extra.VIZ: ("matplotlib",),
    Extra.GRAPH: ("spark_dsg",),
    Extra.LIVE: ("rerun",),
}
_EXTRA_OF_MODULE: dict[str, Extra] = {m: extra for extra, mods in MODULES.items() for m in mods}


def missing_extra(extra: Extra, what: str) -> MissingExtraError:
    """The error saying that ``what`` (a command or a module) needs ``extra``."""
    return MissingExtraError(extra.value, what)


def require(what: str, *extras: Extra) -> None:
    """Raise :class:`MissingExtraError` unless every module of ``extras`` is installed (nothing is imported)."""
    for extra in extras:
        if any(importlib.util.find_spec(m) is None for m in MODULES[extra]):
            raise missing_extra(extra, what)


def extra_for_import_error(exc: ImportError) -> Extra | None:
    """The extra whose module ``exc`` failed to import because it is not installed, else None (an installed
    module that fails inside is not a missing extra)."""
    top = (exc.name or "").split(".")[0]
    extra = _EXTRA_OF_MODULE.get(top)
    if extra is None or importlib.util.find_spec(top) is not None:
        return None
    return extra


def import_extra(module: str, extra: Extra, what: str) -> ModuleType:
    """``import module``, a module of ``extra``; :class:`MissingExtraError` for ``what`` when it is absent."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        if extra_for_import_error(exc) is extra:
            raise missing_extra(extra, what) from exc
        raise
