"""Text <-> Table V patterns (:class:`WebQuery`): the Table V subset of the query grammar.

:func:`parse_query` reads a sentence with the one grammar (:mod:`semantic_map.web.grammar`) and returns its
"first RELATION second" pattern when it has one: an objects question with one directed relation (not "next
to") and no adjectives or verbs, such as Table V's ``Object(s) on the right of the box?``, ``Box is on the
right of what?``, ``Cup that is on another object?``, ``Ball that is behind the box?`` and their variants
("Which cup is to the right of the box?", "What is on top of the plate?", "Objects under cups?").
:func:`query_text` writes the Table V wording (the dataset's, :func:`semantic_map.tabletop_data.query_text`).
"""

from __future__ import annotations

from ..errors import InputError
from ..tabletop_data.queries import RELATION_PHRASE
from ..tabletop_data.queries import query_text as dataset_query_text
from ..tabletop_data.records import QueryForm
from .grammar import parse_question
from .queries import WebQuery
from .question import AnswerKind, Question, QuestionRelation

__all__ = ["parse_query", "query_text", "table_v_pattern"]


def table_v_pattern(question: Question) -> WebQuery:
    """The Table V pattern of a question with one directed relation and no filters."""
    rel, ref = question.relation, question.reference
    if (
        rel is None
        or ref is None
        or rel is QuestionRelation.NEXT_TO
        or question.subject.has_filters
        or ref.has_filters
        or question.kind is not AnswerKind.OBJECTS
    ):
        raise InputError(
            f"query {question.text[:80]!r} is no Table V pattern (a noun or 'objects', one of on, below, left of, "
            "right of, in front of, behind, a noun or 'another object'; no adjectives or verbs); answer it with "
            "semantic_map.web.answer_question"
        )
    return WebQuery(question.subject.noun, rel.value, ref.noun, question.asked.value)


def parse_query(text: str) -> WebQuery:
    """Parse a Table V-like sentence into a :class:`WebQuery`; raises :class:`InputError` naming what is wrong."""
    return table_v_pattern(parse_question(text))


def query_text(query: WebQuery) -> str:
    """The Table V wording of a structured query."""
    if query.first is None and query.second is None:
        return f"Object(s) {RELATION_PHRASE[query.relation]} another object?"
    return dataset_query_text(QueryForm(query.form), query.first, query.relation, query.second)
