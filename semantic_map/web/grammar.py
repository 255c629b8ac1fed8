"""Questions about a tabletop scene as people ask them: the one query grammar, text -> :class:`Question`.

The grammar (case-insensitive; ``?``, ``.``, ``!`` and ``,`` are ignored; "what's" reads "what is"):

::

    question := yes_no | wh | show | phrase
    yes_no   := BE "there" [COUNT] np                 Is there a cup on the plate?  Are there two balls?
              | BE np [RELATION np | ADJECTIVE]       Is the ball on the box?  Is the ball soft?
              | "can" np "be" VERB                    Can the cup be knocked down?
    wh       := WH [ADJECTIVE* HEAD] post             What is on the box?  Which objects can be knocked down?
              | WH BE np RELATION                     What is the cup on?             (asks the reference)
              | np BE RELATION WH [HEAD]              Box is on the right of what?    (Table V)
    show     := ("show" ["me"] | "find" | "list" | "give me" | "point to") np     Show me the tall cylinders.
    phrase   := np                                    the soft ball behind the plate  Cup that is on another object?
    np       := [DETERMINER | COUNT] ADJECTIVE* HEAD post*
    post     := ["that" | "which"] [BE] RELATION np | ["that" | "which"] "can be" VERB | "that" BE ADJECTIVE
    HEAD     := a noun (singular or plural) | object(s) | thing(s) | anything | something | another object

``BE`` is "is"/"are", ``WH`` "what"/"which", ``COUNT`` a number ("two", "3"). A question holds at most one
relation; a "can be VERB" after the reference without "that"/"which" is the subject's ("Which objects next to
the box can be knocked down?"). Relations (:data:`RELATION_WORDS`) map onto the web's directed relations:
"on", "on top of", "in", "inside", "into", "above", "over" -> ``on`` (the web has no containment: an object in
a cup rests on it, on the vertical axis); "under", "below", "beneath", "underneath" -> ``below``; "(to|on) the
left of", "left of" -> ``left``; the same for ``right``; "in front of" -> ``in_front_of``; "behind", "in back
of" -> ``behind``; "next to", "beside" -> ``next_to``: lateral-or-depth adjacency, "a next to b" holds when a
is left of, right of, in front of or behind b. Verbs follow "can be" (:data:`VERB_WORDS`: "pushed left",
"moved forward", "grasped", "picked up", "knocked down", "thrown", "dropped", "shaken", ...).

Why hand-written and not a parser library: the language is closed and small (6 nouns, 10 adjectives, 13
verbs, 7 relations, a dozen shapes); a recursive-descent reader over words is short, has no dependency (the
core install stays numpy/scipy), and at every failure it knows the word it could not read and what it
expected there, which a generated parser (lark, pyparsing) reports only as a position in a token stream.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from types import MappingProxyType

from ..errors import InputError
from ..vocabulary import load_tabletop_vocabulary
from .question import AnswerKind, Asked, Description, Question, QuestionRelation

__all__ = [
    "RELATION_WORDS",
    "SUPPORTED",
    "VERB_WORDS",
    "AnswerKind",
    "Asked",
    "Description",
    "Question",
    "QuestionRelation",
    "parse_question",
]


#: Relation phrase -> relation; the longest phrase at a position is read.
RELATION_WORDS: Mapping[str, QuestionRelation] = MappingProxyType(
    {
        **dict.fromkeys(
            ("on", "on top of", "onto", "upon", "in", "inside", "inside of", "into", "within", "above", "over"),
            QuestionRelation.ON,
        ),
        **dict.fromkeys(("below", "below of", "under", "underneath", "beneath"), QuestionRelation.BELOW),
        **dict.fromkeys(
            ("left of", "to the left of", "on the left of", "at the left of", "on the left side of"),
            QuestionRelation.LEFT,
        ),
        **dict.fromkeys(
            ("right of", "to the right of", "on the right of", "at the right of", "on the right side of"),
            QuestionRelation.RIGHT,
        ),
        **dict.fromkeys(("in front of",), QuestionRelation.IN_FRONT_OF),
        **dict.fromkeys(("behind", "in back of"), QuestionRelation.BEHIND),
        **dict.fromkeys(("next to", "beside", "alongside"), QuestionRelation.NEXT_TO),
    }
)

_DIRECTIONS = {
    "left": "left", "to the left": "left", "right": "right", "to the right": "right", "forward": "forward",
    "forwards": "forward", "ahead": "forward", "backward": "backward", "backwards": "backward", "back": "backward",
}  # fmt: skip


def _verb_words() -> dict[str, str]:
    words = {
        "grasped": "grasp", "grabbed": "grasp", "picked up": "grasp", "lifted": "grasp", "knocked down": "knock_down",
        "knocked over": "knock_down", "toppled": "knock_down", "thrown": "throw", "tossed": "throw",
        "dropped": "drop", "shaken": "shake",
    }  # fmt: skip
    for verb, stem in (("pushed", "push"), ("moved", "move")):
        for phrase, direction in _DIRECTIONS.items():
            words[f"{verb} {phrase}"] = f"{stem}_{direction}"
    return words


#: Verb phrase (after "can be") -> verb of the vocabulary.
VERB_WORDS: Mapping[str, str] = MappingProxyType(_verb_words())

#: The one-line summary of the grammar that an unreadable sentence is answered with.
SUPPORTED = (
    "supported: 'Is the ball on the box?', 'Is there a cup on the plate?', 'Are there two balls?', "
    "'What is on the box?', 'Show me the tall cylinders.', 'Which objects can be knocked down?', "
    "'Cup that is on another object?'"
)

_BE = ("is", "are")
_WH = ("what", "which")
_DETERMINERS = ("the", "a", "an", "any", "some", "all", "every")
_RELATIVE = ("that", "which", "who")
_SHOW = ("show me", "show", "find me", "find", "list", "give me", "point to", "point at", "where are", "where is")
_HEADS = (
    "another object", "an other object", "other objects", "other object", "any object", "any objects",
    "objects", "object", "things", "thing", "ones", "one", "anything", "something", "everything",
)  # fmt: skip
_COUNTS = {w: k for k, w in enumerate(("zero", "one", "two", "three", "four", "five", "six", "seven", "eight",
                                       "nine", "ten"))}  # fmt: skip


def _echo(text: str, limit: int = 80) -> str:
    """``repr(text)``, cut to about ``limit`` characters with its length, so a long input is not echoed whole."""
    if len(text) <= limit:
        return repr(text)
    return f"{text[: limit - 1]!r}… ({len(text)} characters)"


def _tokens(text: str) -> list[str]:
    t = text.lower().replace("what's", "what is").replace("object(s)", "objects").replace("’", "'")
    return [w for w in re.split(r"[\s?!.,;]+", t) if w]


class _Reader:
    """Recursive descent over the words of one sentence."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.words = _tokens(text)
        self.pos = 0
        self.relations = 0
        voc = load_tabletop_vocabulary()
        self.nouns = {n: n for n in voc.nouns} | {n + ("es" if n.endswith("x") else "s"): n for n in voc.nouns}
        self.adjectives = {a for pair in voc.adjective_pairs for a in pair}

    # -- words ------------------------------------------------------------------------------------------
    def peek(self, k: int = 0) -> str | None:
        return self.words[self.pos + k] if self.pos + k < len(self.words) else None

    def at(self, *phrases: str) -> str | None:
        """The longest of ``phrases`` starting at the current word, if any (not consumed)."""
        for ph in sorted(phrases, key=lambda p: -len(p.split())):
            parts = ph.split()
            if self.words[self.pos : self.pos + len(parts)] == parts:
                return ph
        return None

    def take(self, *phrases: str) -> str | None:
        ph = self.at(*phrases)
        if ph is not None:
            self.pos += len(ph.split())
        return ph

    def fail(self, expected: str) -> InputError:
        word = self.peek()
        if word is None:
            got = "the sentence ends"
        elif word in self.nouns or word in self.adjectives or word in _BE or self.at(*RELATION_WORDS):
            got = f"{word!r} cannot stand here"
        else:
            got = f"{_echo(word, 24)} is not a noun, adjective, relation or question word of the grammar"
        return InputError(f"cannot read {_echo(self.text)}: {got}; expected {expected}; {SUPPORTED}")

    # -- phrases ----------------------------------------------------------------------------------------
    def relation(self) -> QuestionRelation | None:
        ph = self.take(*RELATION_WORDS)
        if ph is None:
            return None
        self.relations += 1
        if self.relations > 1:
            self.pos -= len(ph.split())
            raise self.fail("one relation per question")
        return RELATION_WORDS[ph]

    def verb(self) -> str:
        ph = self.take(*VERB_WORDS)
        if ph is None:
            if self.at("pushed", "moved"):
                self.pos += 1
                raise self.fail("a direction after it (left, right, forward, backward)")
            raise self.fail("a verb after 'can be' (pushed left, moved forward, grasped, knocked down, thrown, "
                            "dropped, shaken)")  # fmt: skip
        return VERB_WORDS[ph]

    def count(self) -> int | None:
        w = self.peek()
        if w is not None and (w in _COUNTS or w.isdigit()) and self.peek(1) not in (None, *_BE):
            self.pos += 1
            return _COUNTS[w] if w in _COUNTS else int(w)
        return None

    def head(self, adjectives: list[str]) -> tuple[str | None, bool]:
        """(noun or None, whether a head word was read)."""
        while self.peek() in self.adjectives:
            adjectives.append(str(self.peek()))
            self.pos += 1
        w = self.peek()
        if w in self.nouns:
            self.pos += 1
            return self.nouns[str(w)], True
        if self.take(*_HEADS):
            return None, True
        return None, bool(adjectives)

    def np(self, what: str, allow_relation: bool = True) -> tuple[Description, tuple[QuestionRelation, Description]
                                                                  | None]:  # fmt: skip
        """A noun phrase and its relation clause, if it has one."""
        self.take(*_DETERMINERS)
        adjectives: list[str] = []
        noun, read = self.head(adjectives)
        if not read:
            raise self.fail(what)
        return self.post(noun, adjectives, allow_relation)

    def post(
        self, noun: str | None, adjectives: list[str], allow_relation: bool
    ) -> tuple[Description, tuple[QuestionRelation, Description] | None]:
        verbs: list[str] = []
        clause: tuple[QuestionRelation, Description] | None = None
        while True:
            start = self.pos
            relative = self.take(*_RELATIVE) is not None
            if not allow_relation and not relative:  # a bare "can be ..." after the reference is the subject's
                self.pos = start
                return Description(noun, tuple(adjectives), tuple(verbs)), clause
            be = self.take(*_BE) is not None
            if self.take("can be"):
                verbs.append(self.verb())
                continue
            if be and self.peek() in self.adjectives:
                adjectives.append(str(self.peek()))
                self.pos += 1
                continue
            if allow_relation and self.at(*RELATION_WORDS) and not self._relation_then_wh():
                rel = self.relation()
                assert rel is not None
                ref, _ = self.np("an object after the relation (a noun, 'another object', ...)", False)
                clause = (rel, ref)
                continue
            if relative:
                raise self.fail("a relation, 'can be' and a verb, or 'is' and an adjective after it")
            self.pos = start
            return Description(noun, tuple(adjectives), tuple(verbs)), clause

    def _relation_then_wh(self) -> bool:
        """Whether a relation phrase here is followed by 'what'/'which' (Table V's "Box is on what?")."""
        ph = self.at(*RELATION_WORDS)
        return ph is not None and self.peek(len(ph.split())) in _WH

    def end(self) -> None:
        if self.peek() is not None:
            raise self.fail("the end of the question")


def _question(kind: AnswerKind, subject: Description, clause: tuple[QuestionRelation, Description] | None,
              text: str, count: int | None = None) -> Question:  # fmt: skip
    rel, ref = clause if clause is not None else (None, None)
    return Question(kind, subject, rel, ref, Asked.SUBJECT, count, text)


def parse_question(text: str) -> Question:
    """Read a question of the grammar (module docstring); raises :class:`InputError` naming the word it
    could not read, what it expected there and the supported forms, on one line."""
    r = _Reader(text)
    if not r.words:
        raise InputError(f"empty query; {SUPPORTED}")
    # yes/no
    if r.take("can"):
        subject, clause = r.np("an object after 'can' (e.g. 'Can the cup be knocked down?')", True)
        if not r.take("be"):
            raise r.fail("'be' and a verb (e.g. 'Can the cup be knocked down?')")
        subject = Description(subject.noun, subject.adjectives, (*subject.verbs, r.verb()))
        r.end()
        return _question(AnswerKind.YES_NO, subject, clause, text)
    if r.take(*_BE):
        if r.take("there"):
            count = r.count()
            subject, clause = r.np("an object after 'is there' (a noun, adjectives, 'objects')")
            r.end()
            return _question(AnswerKind.YES_NO, subject, clause, text, count)
        subject, clause = r.np("an object after 'is' (e.g. 'Is the ball on the box?')")
        if clause is None and r.peek() in r.adjectives:
            subject = Description(subject.noun, (*subject.adjectives, str(r.peek())), subject.verbs)
            r.pos += 1
        elif clause is None:
            raise r.fail(
                "a relation (on, in, under, left of, right of, in front of, behind, next to, ...) or an adjective "
                f"({', '.join(sorted(r.adjectives))})"
            )
        r.end()
        return _question(AnswerKind.YES_NO, subject, clause, text)
    # what / which
    if r.take(*_WH):
        adjectives: list[str] = []
        noun, _ = r.head(adjectives)
        at_be = r.pos
        if r.take(*_BE) and not r.at(*RELATION_WORDS) and r.peek() not in r.adjectives and not r.at("can be"):
            # "What is the cup on?": the wh-word is the reference
            subject, clause = r.np("an object or a relation after 'is'", False)
            rel = r.relation()
            if rel is None:
                raise r.fail("a relation at the end (e.g. 'What is the cup on?')")
            r.end()
            ref = Description(noun, tuple(adjectives))
            return Question(AnswerKind.OBJECTS, subject, rel, ref, Asked.REFERENCE, None, text)
        r.pos = at_be
        subject, clause = r.post(noun, adjectives, True)
        if clause is None and not subject.has_filters:
            raise r.fail("a relation or 'can be' and a verb after the question word (e.g. 'What is on the box?')")
        r.end()
        return _question(AnswerKind.OBJECTS, subject, clause, text)
    r.take(*_SHOW)
    subject, clause = r.np("a question word (is, are, what, which, show) or an object (a noun, 'objects', ...)")
    if clause is None and r.take(*_BE):  # "Box is on the right of what?"
        rel = r.relation()
        if rel is None or not r.take(*_WH):
            raise r.fail("a relation and 'what' (e.g. 'Box is on the right of what?')")
        ref_adjectives: list[str] = []
        ref_noun, _ = r.head(ref_adjectives)
        r.end()
        ref = Description(ref_noun, tuple(ref_adjectives))
        return Question(AnswerKind.OBJECTS, subject, rel, ref, Asked.REFERENCE, None, text)
    r.end()
    return _question(AnswerKind.OBJECTS, subject, clause, text)
