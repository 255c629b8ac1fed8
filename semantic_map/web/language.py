"""Text <-> structured spatial queries (the forms of Table V of the concept-web paper, and close variants).

Accepted shapes (case-insensitive, trailing ``?`` optional), with REL one of the relation phrases below:

- ``Object(s) REL the NOUN?``            -> first any,  second NOUN, asked first
- ``NOUN is REL what?`` / ``... which object?`` -> first NOUN, second any, asked second
- ``NOUN that is REL another object?``   -> first NOUN, second any, asked first
- ``NOUN that is REL the NOUN2?``        -> first NOUN, second NOUN2, asked first
- ``Which NOUN is REL the NOUN2?``       -> as the previous form

Relation phrases: on, on top of, below (of), under, beneath, (on|to) the left of, left of, (on|to) the
right of, right of, in front of, behind, in back of. Nouns may be plural (cups, boxes).
"""

from __future__ import annotations

import re

from ..errors import InputError
from ..vocabulary import load_tabletop_vocabulary
from .queries import WebQuery

__all__ = ["RELATION_PHRASES", "parse_query", "query_text"]

#: Phrase -> relation; longest phrases are matched first.
RELATION_PHRASES: dict[str, str] = {
    "on top of": "on",
    "on the left of": "left",
    "to the left of": "left",
    "left of": "left",
    "on the right of": "right",
    "to the right of": "right",
    "right of": "right",
    "in front of": "in_front_of",
    "in back of": "behind",
    "behind": "behind",
    "below of": "below",
    "below": "below",
    "under": "below",
    "beneath": "below",
    "on": "on",
}

#: The phrase :func:`query_text` writes for each relation (Table V wording).
TEXT_PHRASE: dict[str, str] = {
    "on": "on",
    "below": "below",
    "left": "on the left of",
    "right": "on the right of",
    "in_front_of": "in front of",
    "behind": "behind",
}

_ANY = {"another object", "an other object", "other object", "any object", "another", "something", "anything"}
_WHAT = {"what", "which object", "what object", "which objects", "which"}
_FILLER = {"the", "a", "an", "that", "which", "is", "are", "find", "show", "me", "does", "do", "there"}
_OBJECT_WORDS = {"object", "objects", "object(s)", "thing", "things", "one", "ones", "what", "anything"}


def _noun(word: str) -> str | None:
    nouns = load_tabletop_vocabulary().nouns
    w = word.strip()
    if w in nouns:
        return w
    for n in nouns:
        if w in (n + "s", n + "es"):
            return n
    return None


def _echo(text: str, limit: int = 80) -> str:
    """``repr(text)``, cut to about ``limit`` characters with its length, so a long input is not echoed whole."""
    if len(text) <= limit:
        return repr(text)
    return f"{text[: limit - 1]!r}… ({len(text)} characters)"


def _split_relation(text: str) -> tuple[str, str, str]:
    phrases = sorted(RELATION_PHRASES, key=len, reverse=True)
    best: tuple[int, int, str] | None = None
    for ph in phrases:
        for m in re.finditer(rf"(?<![\w(]){re.escape(ph)}(?!\w)", text):
            # the leftmost match wins; among those starting at the same place, the longest
            cand = (m.start(), -len(ph), ph)
            if best is None or cand < best:
                best = cand
    if best is None:
        raise InputError(
            f"no spatial relation in query {_echo(text)}; use one of: on, below, on the left of, on the right of, "
            "in front of, behind"
        )
    start, neg_len, ph = best
    return text[:start].strip(), RELATION_PHRASES[ph], text[start - neg_len :].strip()


def _nouns_in(part: str, original: str) -> list[str | None]:
    out: list[str | None] = []
    for word in part.split():
        if word in _FILLER:
            continue
        n = _noun(word)
        if n is not None:
            out.append(n)
        elif word in _OBJECT_WORDS:
            out.append(None)
        else:
            nouns = load_tabletop_vocabulary().nouns
            raise InputError(f"query {original}: {_echo(word)} is not a noun; expected one of {nouns} or 'object'")
    return out


def parse_query(text: str) -> WebQuery:
    """Parse a query sentence into a :class:`WebQuery`; raises :class:`InputError` naming what is wrong."""
    original = _echo(text)
    t = " ".join(text.strip().lower().rstrip("?.! ").split())
    if not t:
        raise InputError("empty query; ask e.g. 'Object(s) on the right of the box?'")
    left, relation, right = _split_relation(t)
    left = left.removeprefix("which ").removeprefix("what ")
    right = right.strip()
    if right in _WHAT or right.endswith(" what"):
        asked, second = "second", None
    elif right.removeprefix("the ").removeprefix("a ").strip() in _ANY:
        asked, second = "first", None
    else:
        words = _nouns_in(right, original)
        if len(words) != 1:
            raise InputError(
                f"query {original}: expected one reference object after the relation, got {_echo(right)}"
            )
        asked, second = "first", words[0]
    firsts = _nouns_in(left, original)
    if len(firsts) > 1:
        raise InputError(f"query {original}: expected one object before the relation, got {_echo(left)}")
    first = firsts[0] if firsts else None
    if asked == "second" and first is None:
        raise InputError(f"query {original}: 'what' needs a named object before the relation, e.g. 'Box is on what?'")
    return WebQuery(first, relation, second, asked)


def query_text(query: WebQuery) -> str:
    """The Table V wording of a structured query."""
    phrase = TEXT_PHRASE[query.relation]
    if query.first is None:
        target = f"the {query.second}" if query.second is not None else "another object"
        return f"Object(s) {phrase} {target}?"
    head = query.first.capitalize()
    if query.asked == "second":
        return f"{head} is {phrase} what?"
    if query.second is None:
        return f"{head} that is {phrase} another object?"
    return f"{head} that is {phrase} the {query.second}?"
