"""The repository carries what it cites: docs/ holds the design, the protocols and the formats, and no file
of the package, the tools, the tests, README.md or docs/ cites a document or a path outside the repository."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TREES = ("semantic_map", "tools", "tests", "docs")
TEXT_SUFFIXES = {".py", ".md", ".json", ".yaml", ".yml", ".toml", ".txt", ".msg", ".cfg", ".ini"}
# References to things outside the repository (the design notes the project was built from, the papers'
# folder, the shared workspace).
OUTSIDE = re.compile(r"DESIGN\.md|DESIGN's|DESIGN:|\.\./shared|\"shared\"|seeds/|/work/")
# Files that may name the outside on purpose, each for a stated reason:
ALLOWED = {
    "tests/test_docs.py": "this test spells the patterns it looks for",
    "tests/test_vocabulary.py": "compares the shipped vocabulary copies with the canonical spec beside the repository",
    "tests/ros/test_ros_reader.py": "reads the recorded bags of the workspace beside the repository",
    "tests/ros/ros_fixtures.py": "names the folder of those recorded bags for test_ros_reader.py",
}
DOC_LINK = re.compile(r"docs/[\w./-]+?\.md")


def _files() -> list[Path]:
    out = [ROOT / "README.md"]
    for tree in TREES:
        for p in sorted((ROOT / tree).rglob("*")):
            if p.is_file() and p.suffix in TEXT_SUFFIXES and "__pycache__" not in p.parts:
                out.append(p)
    return out


def test_docs_exist():
    for name in ("design.md", "protocols.md", "formats.md"):
        text = (ROOT / "docs" / name).read_text(encoding="utf-8")
        assert text.startswith("# ") and len(text) > 2000, name


def test_nothing_cites_files_outside_the_repository():
    found = []
    for p in _files():
        rel = p.relative_to(ROOT).as_posix()
        if rel in ALLOWED:
            continue
        for n, line in enumerate(p.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            if OUTSIDE.search(line):
                found.append(f"{rel}:{n}: {line.strip()[:100]}")
    assert not found, "cites something outside the repository:\n" + "\n".join(found)


def test_the_allowed_files_exist_and_need_it():
    for rel in ALLOWED:
        assert OUTSIDE.search((ROOT / rel).read_text(encoding="utf-8")), f"{rel} no longer needs its exemption"


def test_every_cited_doc_exists():
    missing = []
    for p in _files():
        for link in DOC_LINK.findall(p.read_text(encoding="utf-8", errors="replace")):
            if not (ROOT / link).is_file():
                missing.append(f"{p.relative_to(ROOT).as_posix()}: {link}")
    assert not missing, "\n".join(missing)
