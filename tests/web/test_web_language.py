"""Text <-> structured queries: the Table V forms, variants, round trips and helpful errors."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from semantic_map.errors import InputError
from semantic_map.tabletop_data import QueryForm, parse_query_text
from semantic_map.tabletop_data import query_text as data_query_text
from semantic_map.vocabulary import load_tabletop_vocabulary
from semantic_map.web.language import parse_query, query_text
from semantic_map.web.queries import WebQuery

VOC = load_tabletop_vocabulary()


@pytest.mark.parametrize(
    ("text", "expected"),
    [  # the eight queries of Table V
        ("Object(s) on the right of the box?", WebQuery(None, "right", "box", "first")),
        ("Object(s) behind the box?", WebQuery(None, "behind", "box", "first")),
        ("Box is on the right of what?", WebQuery("box", "right", None, "second")),
        ("Box is in front of what?", WebQuery("box", "in_front_of", None, "second")),
        ("Box is below of what?", WebQuery("box", "below", None, "second")),
        ("Cup that is on another object?", WebQuery("cup", "on", None, "first")),
        ("Cup that is on the right of another object?", WebQuery("cup", "right", None, "first")),
        ("Ball that is behind the box?", WebQuery("ball", "behind", "box", "first")),
        # variants
        ("which cup is to the right of the box", WebQuery("cup", "right", "box", "first")),
        ("Ball is on the left of which object?", WebQuery("ball", "left", None, "second")),
        ("What is on top of the plate?", WebQuery(None, "on", "plate", "first")),
        ("Objects under cups?", WebQuery(None, "below", "cup", "first")),
        ("The tool that is left of the cylinder", WebQuery("tool", "left", "cylinder", "first")),
    ],
)
def test_parse_forms(text: str, expected: WebQuery) -> None:
    assert parse_query(text) == expected


def test_forms_named_as_in_the_dataset() -> None:
    assert parse_query("Object(s) behind the box?").form == QueryForm.OBJECTS_REL_NOUN.value
    assert parse_query("Box is in front of what?").form == QueryForm.NOUN_IS_REL_WHAT.value
    assert parse_query("Cup that is on another object?").form == QueryForm.NOUN_REL_ANOTHER.value
    assert parse_query("Ball that is behind the box?").form == QueryForm.NOUN_REL_NOUN.value


queries = st.builds(
    lambda first, rel, second, asked: WebQuery(first, rel, second, asked),
    st.one_of(st.none(), st.sampled_from(VOC.nouns)),
    st.sampled_from(VOC.spatial_relations),
    st.one_of(st.none(), st.sampled_from(VOC.nouns)),
    st.sampled_from(["first", "second"]),
).filter(lambda q: not (q.asked == "second" and (q.first is None or q.second is not None)))


@given(queries)
def test_round_trip(q: WebQuery) -> None:
    assert parse_query(query_text(q)) == q


@given(queries.filter(lambda q: q.first is not None or q.second is not None))
def test_agrees_with_the_dataset_wording(q: WebQuery) -> None:
    """The dataset's own sentences parse to the same structure, and ours to the dataset's parser's."""
    form = QueryForm(q.form)
    text = data_query_text(form, q.first, q.relation, q.second)
    assert parse_query(text) == q
    assert parse_query_text(query_text(q)) == (form, q.first, q.relation, q.second, q.asked)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("", "empty query; supported: "),
        ("Cup that is far from the box?", "'far' is not a noun, adjective, relation .*expected a relation"),
        ("Dog that is on the box?", "'dog' is not a noun"),
        ("Is on what?", "'on' cannot stand here; expected an object after 'is'"),
        ("Cup on the box and ball", "'and' is not a noun.*expected the end of the question"),
        ("Is the ball on the box?", "no Table V pattern"),
        ("What is next to the box?", "no Table V pattern"),
        ("Which soft ball is on the box?", "no Table V pattern"),
    ],
)
def test_errors_say_what_is_wrong(text: str, match: str) -> None:
    with pytest.raises(InputError, match=match):
        parse_query(text)
