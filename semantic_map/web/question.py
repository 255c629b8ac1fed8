"""The structured form of a question about a tabletop scene: what the query grammar produces and the web answers.

"subject [RELATION reference]": each side a :class:`Description` (a noun or any object, adjectives and verbs
that must hold), the side asked for, and the kind of answer (yes/no, with an optional exact count or "all",
objects, or how many).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from ..errors import InputError
from ..vocabulary import load_tabletop_vocabulary

__all__ = ["AnswerKind", "Asked", "Description", "Question", "QuestionRelation"]


class AnswerKind(StrEnum):
    """What a question asks for."""

    YES_NO = "yes_no"
    OBJECTS = "objects"
    COUNT = "count"


class Asked(StrEnum):
    """The side of "subject RELATION reference" whose objects answer the question."""

    SUBJECT = "first"
    REFERENCE = "second"


class QuestionRelation(StrEnum):
    """A relation a question can name; each is one or more of the web's directed relations."""

    ON = "on"
    BELOW = "below"
    LEFT = "left"
    RIGHT = "right"
    IN_FRONT_OF = "in_front_of"
    BEHIND = "behind"
    NEXT_TO = "next_to"

    @property
    def directed(self) -> tuple[str, ...]:
        """The web relations it holds through: ``next_to`` is any lateral or depth relation."""
        if self is QuestionRelation.NEXT_TO:
            return ("left", "right", "in_front_of", "behind")
        return (self.value,)


@dataclass(frozen=True)
class Description:
    """Objects described by a noun (None: any object), adjectives and verbs that must all hold."""

    noun: str | None = None
    adjectives: tuple[str, ...] = ()
    verbs: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        voc = load_tabletop_vocabulary()
        if self.noun is not None and self.noun not in voc.nouns:
            raise InputError(f"unknown noun {self.noun!r}; expected one of {voc.nouns} or None (any object)")
        known = {a for pair in voc.adjective_pairs for a in pair}
        for a in self.adjectives:
            if a not in known:
                raise InputError(f"unknown adjective {a!r}; expected one of {sorted(known)}")
        for v in self.verbs:
            if v not in voc.verbs:
                raise InputError(f"unknown verb {v!r}; expected one of {voc.verbs}")

    @property
    def has_filters(self) -> bool:
        return bool(self.adjectives or self.verbs)

    def to_json_dict(self) -> dict[str, Any]:
        return {"noun": self.noun, "adjectives": list(self.adjectives), "verbs": list(self.verbs)}


@dataclass(frozen=True)
class Question:
    """A parsed question: "subject [RELATION reference]", the side asked and what kind of answer.

    ``count`` (yes/no only): the exact number of answer objects asked for ("Are there two balls?"); None asks
    whether there is at least one. ``every`` (yes/no only): whether every object of the subject's noun (any
    object when it names none) answers ("Are all the balls soft?", "Are all cups on the plate?").
    """

    kind: AnswerKind
    subject: Description
    relation: QuestionRelation | None = None
    reference: Description | None = None
    asked: Asked = Asked.SUBJECT
    count: int | None = None
    text: str = field(default="", compare=False)
    every: bool = False

    def __post_init__(self) -> None:
        if (self.relation is None) != (self.reference is None):
            raise InputError("a question's relation and reference come together (both or neither)")
        if self.asked is Asked.REFERENCE and self.relation is None:
            raise InputError("a question without a relation can only ask for its subject")
        if self.count is not None and (self.kind is not AnswerKind.YES_NO or self.count < 0):
            raise InputError(f"count {self.count!r}: only a yes/no question counts, and counts are >= 0")
        if self.every and (self.kind is not AnswerKind.YES_NO or self.count is not None):
            raise InputError("'every' (are all ...?) is a yes/no question without a count")

    @property
    def asked_description(self) -> Description:
        return self.subject if self.asked is Asked.SUBJECT or self.reference is None else self.reference

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "text": self.text,
            "kind": self.kind.value,
            "subject": self.subject.to_json_dict(),
            "relation": None if self.relation is None else self.relation.value,
            "reference": None if self.reference is None else self.reference.to_json_dict(),
            "asked": self.asked.value,
            "count": self.count,
            "every": self.every,
        }
