"""Table V queries: their wording, their parse (the query grammar) and the answer of a "first REL second" pattern."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType

from ..errors import InputError
from .records import QueryForm, relation_axis

__all__ = ["RELATION_PHRASE", "answer_pattern", "parse_query_text", "query_text"]

RELATION_PHRASE: Mapping[str, str] = MappingProxyType(
    {
        "on": "on",
        "below": "below",
        "left": "on the left of",
        "right": "on the right of",
        "in_front_of": "in front of",
        "behind": "behind",
    }
)


def answer_pattern(
    nouns: Mapping[int, str],
    holds: Callable[[int, str, int], bool],
    first: str | None,
    relation: str,
    second: str | None,
    asked: str,
) -> frozenset[int]:
    """The ids on the ``asked`` side of every match of "first RELATION second" (None: any other object).

    ``nouns`` maps object id -> noun, ``holds(a, rel, b)`` says whether "a rel b" holds. The same function
    gives the truth (with a scene's true nouns and relations) and an answer (with predicted ones).
    """
    if asked not in ("first", "second"):
        raise InputError(f"asked must be 'first' or 'second', got {asked!r}")
    relation_axis(relation)
    out: set[int] = set()
    for a, na in nouns.items():
        if first is not None and na != first:
            continue
        for b, nb in nouns.items():
            if a == b or (second is not None and nb != second):
                continue
            if holds(a, relation, b):
                out.add(a if asked == "first" else b)
    return frozenset(out)


def query_text(form: QueryForm, first: str | None, relation: str, second: str | None) -> str:
    """The Table V wording of a structured query."""
    phrase = RELATION_PHRASE[relation]
    if form is QueryForm.OBJECTS_REL_NOUN:
        return f"Object(s) {phrase} the {second}?"
    if form is QueryForm.NOUN_IS_REL_WHAT:
        return f"{str(first).capitalize()} is {phrase} what?"
    if form is QueryForm.NOUN_REL_ANOTHER:
        return f"{str(first).capitalize()} that is {phrase} another object?"
    return f"{str(first).capitalize()} that is {phrase} the {second}?"


def parse_query_text(text: str) -> tuple[QueryForm, str | None, str, str | None, str]:
    """Parse a Table V query -> (form, first noun or None, relation, second noun or None, asked side).

    Reads the sentence with the project's one query grammar (``semantic_map.web.grammar``): the wordings
    :func:`query_text` writes, case-insensitive, "below of" (as in Table V) and the grammar's variants.
    """
    from ..web.language import parse_query  # the grammar sits with the web that answers it

    q = parse_query(text)
    if q.first is None and q.second is None:
        raise InputError(f"query {text[:80]!r} names no noun; Table V forms name one or two (e.g. 'Cup that is on "
                         "another object?')")  # fmt: skip
    return QueryForm(q.form), q.first, q.relation, q.second, q.asked
