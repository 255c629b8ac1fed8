"""Queries over a scene in the four forms of Table V, with their true answer sets.

Candidates: every form x relation x noun(s) present in the scene (a "noun REL noun" query may name the
same noun twice when the scene holds two of it). A scene's queries are drawn without repetition, half from
candidates with a non-empty answer and half from "no such object" ones where possible (``rng``). The Table V
scene (canonical_3) first gets the eight queries of Table V itself.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from ...tabletop_data import Query, QueryForm, Scene, answer_pattern, parse_query_text, query_text
from ...vocabulary import load_tabletop_vocabulary

__all__ = ["TABLE_V_QUERIES", "candidate_queries", "scene_queries"]

TABLE_V_QUERIES = (
    "Object(s) on the right of the box?",
    "Object(s) behind the box?",
    "Box is on the right of what?",
    "Box is in front of what?",
    "Box is below of what?",
    "Cup that is on another object?",
    "Cup that is on the right of another object?",
    "Ball that is behind the box?",
)


def _query(scene: Scene, k: int, form: QueryForm, first: str | None, rel: str, second: str | None, asked: str) -> Query:
    answer = answer_pattern(scene.nouns, scene.holds, first, rel, second, asked)
    return Query(
        f"{scene.id}/q{k:02d}", scene.id, query_text(form, first, rel, second), form, first, rel, second, asked, answer
    )


def candidate_queries(scene: Scene) -> list[tuple[QueryForm, str | None, str, str | None, str]]:
    """Every structured query the scene's nouns allow, in a fixed order."""
    counts = Counter(scene.nouns.values())
    present = [n for n in load_tabletop_vocabulary().nouns if n in counts]
    out: list[tuple[QueryForm, str | None, str, str | None, str]] = []
    for rel in load_tabletop_vocabulary().spatial_relations:
        for n in present:
            out.append((QueryForm.OBJECTS_REL_NOUN, None, rel, n, "first"))
            out.append((QueryForm.NOUN_IS_REL_WHAT, n, rel, None, "second"))
            out.append((QueryForm.NOUN_REL_ANOTHER, n, rel, None, "first"))
            for m in present:
                if m != n or counts[n] > 1:
                    out.append((QueryForm.NOUN_REL_NOUN, n, rel, m, "first"))
    return out


def scene_queries(scene: Scene, n: int, rng: np.random.Generator) -> tuple[Query, ...]:
    """``n`` queries of a scene (fewer if the scene allows fewer)."""
    chosen: list[tuple[QueryForm, str | None, str, str | None, str]] = []
    if scene.id == "canonical_3":
        chosen += [parse_query_text(t) for t in TABLE_V_QUERIES]
    cands = [c for c in candidate_queries(scene) if c not in chosen]
    answers = [answer_pattern(scene.nouns, scene.holds, c[1], c[2], c[3], c[4]) for c in cands]
    full = [c for c, a in zip(cands, answers, strict=True) if a]
    empty = [c for c, a in zip(cands, answers, strict=True) if not a]
    rest = max(0, n - len(chosen))
    n_full = min(len(full), (rest + 1) // 2)
    n_empty = min(len(empty), rest - n_full)
    n_full = min(len(full), rest - n_empty)
    pick_full = rng.choice(len(full), size=n_full, replace=False) if n_full else np.array([], dtype=np.int64)
    pick_empty = rng.choice(len(empty), size=n_empty, replace=False) if n_empty else np.array([], dtype=np.int64)
    chosen += [full[int(i)] for i in sorted(pick_full)] + [empty[int(i)] for i in sorted(pick_empty)]
    order = rng.permutation(len(chosen))
    return tuple(_query(scene, k, *chosen[int(i)]) for k, i in enumerate(order))
