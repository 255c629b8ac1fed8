"""Print the names of pyproject.toml's requirements without their version bounds (for `make test-latest`).

``python tools/unbounded_requirements.py all dev`` -> the core dependencies and those of the extras named
(an extra that names this package's own extras, like ``all``, is expanded), one name a line.
"""

from __future__ import annotations

import re
import sys
import tomllib
from pathlib import Path

PYPROJECT = Path(__file__).resolve().parent.parent / "pyproject.toml"
_NAME = re.compile(r"^\s*([A-Za-z0-9][A-Za-z0-9._-]*)(\[([^\]]*)\])?")


def unbounded(extras: list[str], pyproject: Path = PYPROJECT) -> list[str]:
    """The names (with their extras) of the core requirements and of ``extras``, bounds dropped."""
    project = tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]
    optional: dict[str, list[str]] = project.get("optional-dependencies", {})
    names: list[str] = []
    expanded: set[str] = set()

    def add(requirements: list[str]) -> None:
        for req in requirements:
            m = _NAME.match(req)
            if m is None:
                raise SystemExit(f"error: cannot read the requirement {req!r} in {pyproject}")
            if m.group(1) == project["name"]:
                add_extras([e.strip() for e in (m.group(3) or "").split(",") if e.strip()])
            elif m.group(0).strip() not in names:
                names.append(m.group(0).strip())

    def add_extras(wanted: list[str]) -> None:
        for extra in wanted:
            if extra not in optional:
                raise SystemExit(f"error: no extra {extra!r} in {pyproject} (extras: {', '.join(sorted(optional))})")
            if extra not in expanded:
                expanded.add(extra)
                add(optional[extra])

    add(project["dependencies"])
    add_extras(extras)
    return names


if __name__ == "__main__":
    print("\n".join(unbounded(sys.argv[1:])))
