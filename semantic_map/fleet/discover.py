"""Which bags a batch replays, and the collision-free output folder of each.

An argument is a bag when it is a ``.bag``, ``.mcap`` or ``.db3`` file or a ROS 2 bag folder (a folder
holding ``metadata.yaml``); any other folder is searched recursively for bags (a ROS 2 bag folder is one
bag: its storage files are not listed again). Bags are listed in argument order, each folder's bags
sorted by path, and a bag named twice is replayed once.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Sequence
from pathlib import Path

from ..errors import InputError

__all__ = ["BAG_SUFFIXES", "RESERVED_NAMES", "find_bags", "folder_names"]

BAG_SUFFIXES = frozenset({".bag", ".mcap", ".db3"})
RESERVED_NAMES = frozenset({"report.json", "report.csv"})  # the batch's own files under --out
_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")


def _is_bag_dir(path: Path) -> bool:
    return (path / "metadata.yaml").is_file()


def _walk(folder: Path) -> list[Path]:
    found: list[Path] = []
    for root, dirs, files in os.walk(folder):
        here = Path(root)
        bag_dirs = [d for d in dirs if _is_bag_dir(here / d)]
        found += [here / d for d in bag_dirs]
        dirs[:] = sorted(d for d in dirs if d not in bag_dirs and not d.startswith("."))
        found += [here / f for f in files if Path(f).suffix.lower() in BAG_SUFFIXES and not f.startswith(".")]
    return sorted(found)


def find_bags(arguments: Iterable[str | os.PathLike[str]] | str | os.PathLike[str]) -> list[Path]:
    """The bags named by ``arguments`` (bags or folders to search; one path alone is fine), in order,
    without repeats.

    InputError for a path that does not exist, and when no bag is found at all.
    """
    if isinstance(arguments, str | os.PathLike):
        arguments = [arguments]
    bags: list[Path] = []
    seen: set[Path] = set()
    searched: list[str] = []
    for arg in arguments:
        path = Path(arg)
        if not path.exists():
            raise InputError(f"{str(path)!r} does not exist; give bags (.bag, .mcap, .db3, ROS 2 bag folders) "
                             "or folders holding them")  # fmt: skip
        if path.is_file() or _is_bag_dir(path):
            candidates = [path]
        else:
            candidates = _walk(path)
            searched.append(str(path))
        for bag in candidates:
            key = bag.resolve()
            if key not in seen:
                seen.add(key)
                bags.append(bag)
    if not bags:
        where = ", ".join(repr(s) for s in searched) or "the arguments"
        raise InputError(f"no bags found in {where}; expected .bag, .mcap or .db3 files or ROS 2 bag folders "
                         "(holding metadata.yaml)")  # fmt: skip
    return bags


def _safe(text: str) -> str:
    return _UNSAFE.sub("_", text).strip(".") or "bag"


def _name_parts(bag: Path) -> list[str]:
    """The bag's own name (suffix joined by ``_``), then the folders above it, innermost first."""
    own = bag.name if not bag.suffix or not bag.stem else f"{bag.stem}_{bag.suffix[1:]}"
    folders = [p for p in reversed(Path(os.path.abspath(bag)).parent.parts) if p.strip("/\\")]
    return [_safe(own)] + [_safe(p) for p in folders]


def folder_names(bags: Sequence[Path]) -> list[str]:
    """One output folder name per bag, distinct even on a case-insensitive file system.

    A bag's folder is named after the bag: its file name with the suffix joined by ``_`` (``run.mcap`` ->
    ``run_mcap``; a ROS 2 folder keeps its name), characters outside ``[A-Za-z0-9._-]`` replaced by ``_``.
    Bags whose names collide are all prefixed with their parent folder (``day1_run_mcap``,
    ``day2_run_mcap``), then the grandparent, while that tells them apart; any collision left gets ``-2``,
    ``-3`` ... in bag order. The same list of bags always gives the same names.
    """
    parts = [_name_parts(b) for b in bags]
    depth = [1] * len(bags)

    def name(i: int) -> str:
        return "_".join(reversed(parts[i][: depth[i]]))

    grew = True
    while grew:
        groups: dict[str, list[int]] = {}
        for i in range(len(bags)):
            groups.setdefault(name(i).lower(), []).append(i)
        grew = False
        for members in groups.values():
            if len(members) > 1:
                for i in members:
                    if depth[i] < len(parts[i]):
                        depth[i] += 1
                        grew = True
    taken = {n.lower() for n in RESERVED_NAMES}
    names: list[str] = []
    for i in range(len(bags)):
        base = name(i)
        candidate, k = base, 1
        while candidate.lower() in taken:
            k += 1
            candidate = f"{base}-{k}"
        taken.add(candidate.lower())
        names.append(candidate)
    return names
