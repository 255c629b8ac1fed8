"""The words of the query grammar (:mod:`semantic_map.web.grammar`): the phrases it reads, one table each.

Relations (:data:`RELATION_WORDS`), verbs in both voices from one table of forms (:data:`VERB_WORDS` after
"can be", :data:`ACTIVE_VERB_WORDS` after "can I"), and the closed word classes of the grammar's rules
(``BE``, ``WH``, ``DETERMINERS`` ...). ``GRAMMAR_WORDS`` is every word of them: a word of a sentence that is
neither one of these nor a noun or adjective of the vocabulary is what the grammar names when it refuses it.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from .question import QuestionRelation

__all__ = ["ACTIVE_VERB_WORDS", "RELATION_WORDS", "SUPPORTED", "VERB_WORDS"]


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
        **dict.fromkeys(
            ("next to", "beside", "alongside", "near", "near to", "close to", "adjacent to", "by the side of"),
            QuestionRelation.NEXT_TO,
        ),
    }
)

_DIRECTIONS = {
    "left": "left", "to the left": "left", "right": "right", "to the right": "right", "forward": "forward",
    "forwards": "forward", "ahead": "forward", "backward": "backward", "backwards": "backward", "back": "backward",
}  # fmt: skip


#: (base form, past participle, verb or verb stem): the one table both voices are read from; "push" and
#: "move" take a direction after them (``push_left`` ...).
_VERB_FORMS = (
    ("grasp", "grasped", "grasp"), ("grab", "grabbed", "grasp"), ("pick up", "picked up", "grasp"),
    ("lift", "lifted", "grasp"), ("knock down", "knocked down", "knock_down"),
    ("knock over", "knocked over", "knock_down"), ("topple", "toppled", "knock_down"),
    ("tip over", "tipped over", "knock_down"), ("throw", "thrown", "throw"), ("toss", "tossed", "throw"),
    ("drop", "dropped", "drop"), ("shake", "shaken", "shake"), ("push", "pushed", "push"), ("move", "moved", "move"),
)  # fmt: skip
_DIRECTED_STEMS = ("push", "move")


def _verb_words(form: int) -> dict[str, str]:
    """Phrase -> verb for one column of :data:`_VERB_FORMS` (0: base form, 1: past participle)."""
    words: dict[str, str] = {}
    for entry in _VERB_FORMS:
        phrase, stem = entry[form], entry[2]
        if stem in _DIRECTED_STEMS:
            for direction_phrase, direction in _DIRECTIONS.items():
                words[f"{phrase} {direction_phrase}"] = f"{stem}_{direction}"
        else:
            words[phrase] = stem
    return words


#: Verb phrase (after "can be") -> verb of the vocabulary.
VERB_WORDS: Mapping[str, str] = MappingProxyType(_verb_words(1))

#: Verb phrase in the active voice (after "can I", "that you can") -> verb of the vocabulary.
ACTIVE_VERB_WORDS: Mapping[str, str] = MappingProxyType(_verb_words(0))

#: The one-line summary of the grammar that an unreadable sentence is answered with.
SUPPORTED = (
    "supported: 'Is the ball on the box?', 'Is there a cup on the plate?', 'Are there two balls?', "
    "'How many cups are on the box?', 'Are all the balls soft?', 'What is on the box?', "
    "'Show me the tall cylinders.', 'Which objects can be knocked down?', 'What can I pick up?', "
    "'Cup that is on another object?'"
)

BE = ("is", "are")
WH = ("what", "which")
DETERMINERS = ("the", "a", "an", "any", "some", "all", "every", "each", "all of the", "each of the", "both")
OTHER = ("another", "other")  # before any head ("the other ball", "another object", "Which other cups ...")
NOT = "not"  # before an adjective: its antonym (the adjectives are exclusive pairs)
EVERY = ("all", "every", "each", "both")
POSTURES = (
    "lying", "sitting", "standing", "resting", "placed", "located", "lies", "lie", "sits", "sit", "stands",
    "stand", "rests", "rest",
)  # fmt: skip
AGENTS = ("i", "we", "you", "the robot", "a robot", "the arm")
HOW_MANY = ("how many", "count the number of", "count all the", "count all", "count the", "count")
THERE = (
    "are there", "is there", "there are", "there is", "do you see", "can you see", "do i see", "can i see",
    "do we see", "are visible", "is visible", "are present", "exist",
)  # fmt: skip
TABLE = ("on the table", "on the tabletop", "on the desk")  # where every object is: not a relation
RELATIVE = ("that", "which", "who")
SHOW = ("show me", "show", "find me", "find", "list", "give me", "point to", "point at", "where are", "where is")
HEADS = (
    "any object", "any objects", "objects", "object", "things", "thing", "ones", "one", "anything", "something",
    "everything",
)  # fmt: skip
COUNTS = {w: k for k, w in enumerate(("zero", "one", "two", "three", "four", "five", "six", "seven", "eight",
                                       "nine", "ten"))}  # fmt: skip


#: every word of the phrases the grammar reads besides nouns and adjectives
GRAMMAR_WORDS = frozenset(word for phrase in (
    *RELATION_WORDS, *VERB_WORDS, *ACTIVE_VERB_WORDS, *BE, *WH, *DETERMINERS, *RELATIVE, *SHOW, *HEADS,
    *POSTURES, *AGENTS, *HOW_MANY, *THERE, *TABLE, *COUNTS, *OTHER, "can", "be", "there", NOT,
) for word in phrase.split())  # fmt: skip
