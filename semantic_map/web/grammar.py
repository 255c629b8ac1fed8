"""Questions about a tabletop scene as people ask them: the one query grammar, text -> :class:`Question`.

The grammar (case-insensitive; ``?``, ``.``, ``!`` and ``,`` are ignored; "what's" reads "what is"):

::

    question := how_many | yes_no | wh | show | phrase
    how_many := ("how many" | "count") [ADJECTIVE* HEAD] post [THERE post]   How many cups are on the box?
    yes_no   := BE "there" [COUNT] np                 Is there a cup on the plate?  Are there two balls?
              | BE [EVERY] np [RELATION np | ADJ]     Is the ball on the box?  Are all the balls soft?
              | "can" np "be" VERB                    Can the cup be knocked down?
              | "can" AGENT ACTIVE_VERB np            Can I pick up the cup?
    wh       := WH [ADJECTIVE* HEAD] post             What is on the box?  What can I pick up?
              | WH BE np RELATION                     What is the cup on?             (asks the reference)
              | WH BE np RELATION np                  What is the object on the box?  (asks the subject)
              | WH BE np                              Which is the tall cup?          (the np's objects)
              | np BE RELATION WH [HEAD]              Box is on the right of what?    (Table V)
    show     := ("show" ["me"] | "find" | "list" | "give me" | "point to") np     Show me the tall cylinders.
    phrase   := np                                    the soft ball behind the plate  Cup that is on another object?
    np       := DETERMINER* [COUNT] ADJECTIVE* HEAD post*
    post     := ["that" | "which"] [BE] [POSTURE] RELATION np | ["that" | "which"] "can be" VERB
              | ["that"] ("can" AGENT | AGENT "can") ACTIVE_VERB | "that" BE ADJ | [BE] "on the table"
    HEAD     := ["other" | "another"] (a noun (singular or plural) | object(s) | thing(s) | anything | something)
    ADJ      := ["not"] ADJECTIVE                     not round = edgy: the adjectives come in antonym pairs

``BE`` is "is"/"are", ``WH`` "what"/"which", ``DETERMINER`` "the", "a", "any", "all" ... ("the other ball",
"another cup": an object never stands in a relation to itself, so "other" adds nothing to the noun), ``COUNT``
a number ("two", "3"), ``EVERY`` "all"/"every"/"each"
(the question holds for every object of the noun), ``AGENT`` "I"/"we"/"you"/"the robot", ``POSTURE``
"lies", "sits", "stands", "rests", "is lying" ... (read as "is"), ``THERE`` "are there", "do you see" ....
"On the table" is where every object is: it is no relation ("How many objects are on the table?" counts them
all). A question holds at most one relation; a "can be VERB" after the reference without "that"/"which" is the
subject's ("Which objects next to the box can be knocked down?"). Relations (:data:`RELATION_WORDS`) map onto
the web's directed relations: "on", "on top of", "in", "inside", "into", "above", "over" -> ``on`` (the web has
no containment: an object in a cup rests on it, on the vertical axis); "under", "below", "beneath",
"underneath" -> ``below``; "(to|on) the left of", "left of" -> ``left``; the same for ``right``; "in front of"
-> ``in_front_of``; "behind", "in back of" -> ``behind``; "next to", "beside", "near", "close to", "adjacent
to" -> ``next_to``: lateral-or-depth adjacency, "a next to b" holds when a is left of, right of, in front of or
behind b. Verbs follow "can be" (:data:`VERB_WORDS`: "pushed left", "moved forward", "grasped", "picked up",
"knocked down", "thrown", "dropped", "shaken", ...) or, in the active voice, "can I"
(:data:`ACTIVE_VERB_WORDS`: "push left", "pick up", "knock over", "throw" ...); both come from one table.
Comparatives and superlatives ("taller", "closest"), colours and verbs outside the vocabulary are refused.

Why hand-written and not a parser library: the language is closed and small (6 nouns, 10 adjectives, 13
verbs, 7 relations, a dozen shapes); a recursive-descent reader over words is short, has no dependency (the
core install stays numpy/scipy), and at every failure it knows the word it could not read and what it
expected there, which a generated parser (lark, pyparsing) reports only as a position in a token stream.
"""

from __future__ import annotations

import re

from ..errors import InputError
from ..vocabulary import load_tabletop_vocabulary
from .lexicon import (
    ACTIVE_VERB_WORDS,
    AGENTS,
    BE,
    COUNTS,
    DETERMINERS,
    EVERY,
    GRAMMAR_WORDS,
    HEADS,
    HOW_MANY,
    NOT,
    OTHER,
    POSTURES,
    RELATION_WORDS,
    RELATIVE,
    SHOW,
    SUPPORTED,
    TABLE,
    THERE,
    VERB_WORDS,
    WH,
)
from .question import AnswerKind, Asked, Description, Question, QuestionRelation

__all__ = [
    "ACTIVE_VERB_WORDS",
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
        self.table = False  # "on the table" was read: every object is there, it is no relation
        voc = load_tabletop_vocabulary()
        self.nouns = {n: n for n in voc.nouns} | {n + ("es" if n.endswith("x") else "s"): n for n in voc.nouns}
        self.adjectives = {a for pair in voc.adjective_pairs for a in pair}
        self.antonyms = {a: b for x, y in voc.adjective_pairs for a, b in ((x, y), (y, x))}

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
        after = self.peek(1)
        if (word in BE or word == NOT) and after is not None and not self._known(after):
            # "are purple", "not purple": the unknown word is the news
            word = after
        if word is None:
            got = "the sentence ends"
        elif word == NOT:
            got = "'not' negates an adjective only (not round: edgy); it cannot stand here"
        elif word in self.nouns or word in self.adjectives or word in BE or self.at(*RELATION_WORDS):
            got = f"{word!r} cannot stand here"
        else:
            got = f"{_echo(word, 24)} is not a noun, adjective, relation or question word of the grammar"
        return InputError(f"cannot read {_echo(self.text)}: {got}; expected {expected}; {SUPPORTED}")

    def _known(self, word: str) -> bool:
        return word in self.nouns or word in self.adjectives or word in GRAMMAR_WORDS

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

    def at_adjective(self) -> bool:
        """Whether an adjective, or "not" and an adjective, starts here."""
        return self.peek() in self.adjectives or (self.peek() == NOT and self.peek(1) in self.adjectives)

    def adjective(self) -> str | None:
        """Reads an adjective, or "not" and an adjective as its antonym ("not round" -> "edgy"); None (nothing
        read) when neither starts here."""
        if not self.at_adjective():
            return None
        negated = self.take(NOT) is not None
        word = str(self.peek())
        self.pos += 1
        return self.antonyms[word] if negated else word

    def verb(self, active: bool = False) -> str:
        words = ACTIVE_VERB_WORDS if active else VERB_WORDS
        ph = self.take(*words)
        if ph is None:
            if self.at("pushed", "moved", "push", "move"):
                self.pos += 1
                raise self.fail("a direction after it (left, right, forward, backward)")
            if active:
                raise self.fail("a verb after 'can' (push left, move forward, grasp, pick up, knock down, throw, "
                                "drop, shake)")  # fmt: skip
            raise self.fail("a verb after 'can be' (pushed left, moved forward, grasped, knocked down, thrown, "
                            "dropped, shaken)")  # fmt: skip
        return words[ph]

    def active_can(self) -> bool:
        """Reads "can I" / "I can" (any agent: we, you, the robot ...) before an active verb."""
        start = self.pos
        if self.take("can") and self.take(*AGENTS):
            return True
        self.pos = start
        if self.take(*AGENTS) and self.take("can"):
            return True
        self.pos = start
        return False

    def count(self) -> int | None:
        w = self.peek()
        if w is not None and (w in COUNTS or w.isdigit()) and self.peek(1) not in (None, *BE):
            self.pos += 1
            return COUNTS[w] if w in COUNTS else int(w)
        return None

    def head(self, adjectives: list[str]) -> tuple[str | None, bool]:
        """(noun or None, whether a head word was read)."""
        self.take(*OTHER)
        while self.peek() in self.adjectives:
            adjectives.append(str(self.peek()))
            self.pos += 1
        w = self.peek()
        if w in self.nouns:
            self.pos += 1
            return self.nouns[str(w)], True
        if self.take(*HEADS):
            return None, True
        return None, bool(adjectives)

    def np(self, what: str, allow_relation: bool = True) -> tuple[Description, tuple[QuestionRelation, Description]
                                                                  | None]:  # fmt: skip
        """A noun phrase and its relation clause, if it has one."""
        while self.take(*DETERMINERS):
            pass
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
            relative = self.take(*RELATIVE) is not None
            if not allow_relation and not relative:  # a bare "can be ..." after the reference is the subject's
                self.pos = start
                return Description(noun, tuple(adjectives), tuple(verbs)), clause
            be = self.take(*BE) is not None
            be = self.take(*POSTURES) is not None or be  # "lies on", "is standing on"
            if self.take("can be"):
                verbs.append(self.verb())
                continue
            if self.active_can():
                verbs.append(self.verb(active=True))
                continue
            adjective = self.adjective() if be else None
            if adjective is not None:
                adjectives.append(adjective)
                continue
            if self.take(*TABLE):
                self.table = True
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
        return ph is not None and self.peek(len(ph.split())) in WH

    def end(self) -> None:
        if self.peek() is not None:
            raise self.fail("the end of the question")


def _question(kind: AnswerKind, subject: Description, clause: tuple[QuestionRelation, Description] | None,
              text: str, count: int | None = None, every: bool = False) -> Question:  # fmt: skip
    rel, ref = clause if clause is not None else (None, None)
    return Question(kind, subject, rel, ref, Asked.SUBJECT, count, text, every)


def _how_many(r: _Reader, text: str) -> Question:
    """After "how many" / "count": the objects to count, a relation before or after "are there"."""
    r.take("of the", "of")
    adjectives: list[str] = []
    noun, _ = r.head(adjectives)
    subject, clause = r.post(noun, adjectives, True)
    if r.take(*THERE) and clause is None:  # "How many balls are there on the plate?"
        more, clause = r.post(subject.noun, list(subject.adjectives), True)
        subject = Description(more.noun, more.adjectives, (*subject.verbs, *more.verbs))
    r.end()
    return _question(AnswerKind.COUNT, subject, clause, text)


def _can(r: _Reader, text: str) -> Question:
    """After "can": "Can I pick up the cup?" (an agent, an active verb, the object) or "Can the cup be knocked
    down?" (the object, "be", a verb)."""
    if r.take(*AGENTS):
        verb = r.verb(active=True)
        subject, clause = r.np("an object after the verb (e.g. 'Can I pick up the cup?')", True)
    else:
        subject, clause = r.np("an object after 'can' (e.g. 'Can the cup be knocked down?')", True)
        if not r.take("be"):
            raise r.fail("'be' and a verb (e.g. 'Can the cup be knocked down?')")
        verb = r.verb()
    subject = Description(subject.noun, subject.adjectives, (*subject.verbs, verb))
    r.end()
    return _question(AnswerKind.YES_NO, subject, clause, text)


def _wh(r: _Reader, text: str) -> Question:
    """After "what" / "which"."""
    adjectives: list[str] = []
    noun, _ = r.head(adjectives)
    at_be = r.pos
    if (
        r.take(*BE)
        and not r.at(*RELATION_WORDS, *TABLE, *POSTURES, "can be")
        and not r.at_adjective()
        and not r.active_can()
    ):
        # "What is the cup on?": the wh-word is the reference; "What is the object on the box?": the subject
        subject, clause = r.np("an object or a relation after 'is'", False)
        rel = r.relation()
        if rel is None and r.peek() is None and (subject.noun is not None or subject.has_filters):
            # "Which is the tall cup?": the wh-word asks for the objects the noun phrase describes
            subject = Description(subject.noun or noun, (*adjectives, *subject.adjectives), subject.verbs)
            return _question(AnswerKind.OBJECTS, subject, None, text)
        if rel is None:
            raise r.fail("a relation at the end (e.g. 'What is the cup on?')")
        if r.peek() is not None:
            ref, _ = r.np("an object after the relation (a noun, 'another object', ...)", False)
            r.end()
            subject = Description(subject.noun or noun, (*adjectives, *subject.adjectives), subject.verbs)
            return _question(AnswerKind.OBJECTS, subject, (rel, ref), text)
        r.end()
        ref = Description(noun, tuple(adjectives))
        return Question(AnswerKind.OBJECTS, subject, rel, ref, Asked.REFERENCE, None, text)
    r.pos = at_be
    subject, clause = r.post(noun, adjectives, True)
    if clause is None and not subject.has_filters and not r.table:
        raise r.fail("a relation or 'can be' and a verb after the question word (e.g. 'What is on the box?')")
    r.end()
    return _question(AnswerKind.OBJECTS, subject, clause, text)


def parse_question(text: str) -> Question:
    """Read a question of the grammar (module docstring); raises :class:`InputError` naming the word it
    could not read, what it expected there and the supported forms, on one line."""
    r = _Reader(text)
    if not r.words:
        raise InputError(f"empty query; {SUPPORTED}")
    if r.take(*HOW_MANY):
        return _how_many(r, text)
    if r.take("can"):
        return _can(r, text)
    if r.take(*BE):  # yes/no
        if r.take("there"):
            count = r.count()
            subject, clause = r.np("an object after 'is there' (a noun, adjectives, 'objects')")
            r.end()
            return _question(AnswerKind.YES_NO, subject, clause, text, count)
        every = r.at(*EVERY) is not None
        subject, clause = r.np("an object after 'is' (e.g. 'Is the ball on the box?')")
        adjective = r.adjective() if clause is None else None
        if adjective is not None:
            subject = Description(subject.noun, (*subject.adjectives, adjective), subject.verbs)
        elif clause is None and not r.table:
            raise r.fail(
                "a relation (on, in, under, left of, right of, in front of, behind, next to, ...) or an adjective "
                f"({', '.join(sorted(r.adjectives))})"
            )
        r.end()
        return _question(AnswerKind.YES_NO, subject, clause, text, every=every)
    if r.take(*WH):
        return _wh(r, text)
    r.take(*SHOW)
    subject, clause = r.np("a question word (is, are, what, which, show) or an object (a noun, 'objects', ...)")
    if clause is None and r.take(*BE):  # "Box is on the right of what?"
        rel = r.relation()
        if rel is None or not r.take(*WH):
            raise r.fail("a relation and 'what' (e.g. 'Box is on the right of what?')")
        ref_adjectives: list[str] = []
        ref_noun, _ = r.head(ref_adjectives)
        r.end()
        ref = Description(ref_noun, tuple(ref_adjectives))
        return Question(AnswerKind.OBJECTS, subject, rel, ref, Asked.REFERENCE, None, text)
    r.end()
    return _question(AnswerKind.OBJECTS, subject, clause, text)
