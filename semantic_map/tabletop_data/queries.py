"""Table V queries: their wording, a parser for it and the answer of a "first RELATION second" pattern."""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from types import MappingProxyType

from ..errors import InputError
from ..vocabulary import load_tabletop_vocabulary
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


_PHRASES = "|".join(re.escape(p) for p in sorted(RELATION_PHRASE.values(), key=len, reverse=True))
_PHRASE_REL = {v: k for k, v in RELATION_PHRASE.items()}
_PATTERNS: tuple[tuple[QueryForm, re.Pattern[str]], ...] = (
    (
        QueryForm.OBJECTS_REL_NOUN,
        re.compile(rf"^objects?(?:\(s\))? (?:that (?:is|are) )?({_PHRASES}) (?:the |a )?(\w+)\?*$"),
    ),
    (QueryForm.NOUN_IS_REL_WHAT, re.compile(rf"^(?:the |a )?(\w+) is ({_PHRASES})(?: of)? (?:what|which object)\?*$")),
    (
        QueryForm.NOUN_REL_ANOTHER,
        re.compile(rf"^(?:the |a )?(\w+) that is ({_PHRASES}) (?:another|an other|any) object\?*$"),
    ),
    (QueryForm.NOUN_REL_NOUN, re.compile(rf"^(?:the |a )?(\w+) that is ({_PHRASES}) (?:the |a )?(\w+)\?*$")),
)


def parse_query_text(text: str) -> tuple[QueryForm, str | None, str, str | None, str]:
    """Parse a Table V query -> (form, first noun or None, relation, second noun or None, asked side).

    Accepts the wordings :func:`query_text` writes, case-insensitive, plus "below of" (as in Table V).
    """
    nouns = load_tabletop_vocabulary().nouns
    t = " ".join(text.strip().lower().replace("below of", "below").split())
    for form, pat in _PATTERNS:
        m = pat.match(t)
        if not m:
            continue
        if form is QueryForm.OBJECTS_REL_NOUN:
            rel, first, second, asked = _PHRASE_REL[m.group(1)], None, m.group(2), "first"
        elif form is QueryForm.NOUN_IS_REL_WHAT:
            first, rel, second, asked = m.group(1), _PHRASE_REL[m.group(2)], None, "second"
        elif form is QueryForm.NOUN_REL_ANOTHER:
            first, rel, second, asked = m.group(1), _PHRASE_REL[m.group(2)], None, "first"
        else:
            first, rel, second, asked = m.group(1), _PHRASE_REL[m.group(2)], m.group(3), "first"
        for n in (first, second):
            if n is not None and n not in nouns:
                raise InputError(f"query {text!r}: {n!r} is not a noun; expected one of {nouns}")
        return form, first, rel, second, asked
    raise InputError(
        f"cannot parse query {text!r}; use a Table V form such as 'Object(s) on the right of the box?', "
        "'Box is on the right of what?', 'Cup that is on another object?' or 'Ball that is behind the box?'"
    )
