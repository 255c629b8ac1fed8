"""The query grammar (semantic_map.web.grammar): every supported form parses to its structure; bad sentences
are refused on one line naming the word, what was expected and the supported forms."""

from __future__ import annotations

import pytest

from semantic_map.errors import InputError
from semantic_map.web.grammar import (
    RELATION_WORDS,
    SUPPORTED,
    VERB_WORDS,
    AnswerKind,
    Asked,
    Description,
    Question,
    QuestionRelation,
    parse_question,
)

YES, OBJ, COUNT = AnswerKind.YES_NO, AnswerKind.OBJECTS, AnswerKind.COUNT
R = QuestionRelation
D = Description
ANY = D()


def q(kind: AnswerKind, subject: D, rel: R | None = None, ref: D | None = None, asked: Asked = Asked.SUBJECT,
      count: int | None = None, every: bool = False) -> Question:  # fmt: skip
    return Question(kind, subject, rel, ref, asked, count, every=every)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # yes / no
        ("Is the ball on the box?", q(YES, D("ball"), R.ON, D("box"))),
        ("Is there a cup on the plate?", q(YES, D("cup"), R.ON, D("plate"))),
        ("Are there two balls?", q(YES, D("ball"), count=2)),
        ("are there 3 tall cylinders", q(YES, D("cylinder", ("tall",)), count=3)),
        ("Is there a ball in the cup?", q(YES, D("ball"), R.ON, D("cup"))),
        ("Is there anything under the plate?", q(YES, ANY, R.BELOW, D("plate"))),
        ("Are there two cups next to the box?", q(YES, D("cup"), R.NEXT_TO, D("box"), count=2)),
        ("Is the ball soft?", q(YES, D("ball", ("soft",)))),
        ("Can the cup be knocked down?", q(YES, D("cup", verbs=("knock_down",)))),
        # what / which / show
        ("What is on the box?", q(OBJ, ANY, R.ON, D("box"))),
        ("What's on the box?", q(OBJ, ANY, R.ON, D("box"))),
        ("What is to the left of the cup?", q(OBJ, ANY, R.LEFT, D("cup"))),
        ("What is next to the plate?", q(OBJ, ANY, R.NEXT_TO, D("plate"))),
        ("Which cup is to the right of the box", q(OBJ, D("cup"), R.RIGHT, D("box"))),
        ("Which objects can be knocked down?", q(OBJ, D(verbs=("knock_down",)))),
        ("Which balls can be pushed left?", q(OBJ, D("ball", verbs=("push_left",)))),
        ("Which ball is soft?", q(OBJ, D("ball", ("soft",)))),
        ("What is the cup on?", q(OBJ, D("cup"), R.ON, ANY, Asked.REFERENCE)),
        ("Show me the tall cylinders.", q(OBJ, D("cylinder", ("tall",)))),
        ("Find the soft balls above the box", q(OBJ, D("ball", ("soft",)), R.ON, D("box"))),
        # adjectives and verbs as filters, on either side
        ("the soft ball behind the plate", q(OBJ, D("ball", ("soft",)), R.BEHIND, D("plate"))),
        (
            "the ball that can be thrown beside the thin plate",
            q(OBJ, D("ball", verbs=("throw",)), R.NEXT_TO, D("plate", ("thin",))),
        ),
        ("Which objects next to the box can be knocked down?", q(OBJ, D(verbs=("knock_down",)), R.NEXT_TO, D("box"))),
        (
            "the ball next to the plate that can be pushed left",
            q(OBJ, D("ball"), R.NEXT_TO, D("plate", verbs=("push_left",))),
        ),
        ("Cups that are tall in front of the box", q(OBJ, D("cup", ("tall",)), R.IN_FRONT_OF, D("box"))),
        # the Table V forms and their variants
        ("Object(s) on the right of the box?", q(OBJ, ANY, R.RIGHT, D("box"))),
        ("Box is on the right of what?", q(OBJ, D("box"), R.RIGHT, ANY, Asked.REFERENCE)),
        ("Box is below of what?", q(OBJ, D("box"), R.BELOW, ANY, Asked.REFERENCE)),
        ("Ball is on the left of which object?", q(OBJ, D("ball"), R.LEFT, ANY, Asked.REFERENCE)),
        ("Cup that is on another object?", q(OBJ, D("cup"), R.ON, ANY)),
        ("Ball that is behind the box?", q(OBJ, D("ball"), R.BEHIND, D("box"))),
        ("Objects under cups?", q(OBJ, ANY, R.BELOW, D("cup"))),
        ("The tool that is left of the cylinder", q(OBJ, D("tool"), R.LEFT, D("cylinder"))),
        ("What is on top of the plate?", q(OBJ, ANY, R.ON, D("plate"))),
        # how many, every, the active voice, postures, "near", "on the table"
        ("How many cups are there?", q(COUNT, D("cup"))),
        ("How many balls are there on the plate?", q(COUNT, D("ball"), R.ON, D("plate"))),
        ("How many soft balls are behind the box?", q(COUNT, D("ball", ("soft",)), R.BEHIND, D("box"))),
        ("How many are on the box?", q(COUNT, ANY, R.ON, D("box"))),
        ("How many objects are on the table?", q(COUNT, ANY)),
        ("How many of the cups are tall?", q(COUNT, D("cup", ("tall",)))),
        ("Count the boxes.", q(COUNT, D("box"))),
        ("Are all the balls soft?", q(YES, D("ball", ("soft",)), every=True)),
        ("Is every cup on the box?", q(YES, D("cup"), R.ON, D("box"), every=True)),
        ("What can I pick up?", q(OBJ, D(verbs=("grasp",)))),
        ("Which cups can the robot knock over?", q(OBJ, D("cup", verbs=("knock_down",)))),
        ("Show me the objects I can throw", q(OBJ, D(verbs=("throw",)))),
        ("Can I pick up the tall cup?", q(YES, D("cup", ("tall",), ("grasp",)))),
        ("Which objects that you can shake are behind the box?", q(OBJ, D(verbs=("shake",)), R.BEHIND, D("box"))),
        ("What lies to the left of the cup?", q(OBJ, ANY, R.LEFT, D("cup"))),
        ("What is standing on the box?", q(OBJ, ANY, R.ON, D("box"))),
        ("Is the ball resting on the box?", q(YES, D("ball"), R.ON, D("box"))),
        ("Which objects are near the plate?", q(OBJ, ANY, R.NEXT_TO, D("plate"))),
        ("Is the cup close to the box?", q(YES, D("cup"), R.NEXT_TO, D("box"))),
        ("What is the object on the box?", q(OBJ, ANY, R.ON, D("box"))),
        ("Which is the tall cup behind the plate?", q(OBJ, D("cup", ("tall",)), R.BEHIND, D("plate"))),
        ("What is on the table?", q(OBJ, ANY)),
        ("Is there a ball on the table?", q(YES, D("ball"))),
        ("Show me all the cups.", q(OBJ, D("cup"))),
        # "other", negated adjectives, "which is the ..."
        ("Which ball is left of the other ball?", q(OBJ, D("ball"), R.LEFT, D("ball"))),
        ("Is the cup on another cup?", q(YES, D("cup"), R.ON, D("cup"))),
        ("Which other cups are behind the box?", q(OBJ, D("cup"), R.BEHIND, D("box"))),
        ("Which objects are not round?", q(OBJ, D(adjectives=("edgy",)))),
        ("Is the ball not soft?", q(YES, D("ball", ("hard",)))),
        ("Show me the cups that are not tall", q(OBJ, D("cup", ("short",)))),
        ("Which is the tall cup?", q(OBJ, D("cup", ("tall",)))),
        ("What is the soft object?", q(OBJ, D(adjectives=("soft",)))),
    ],
)
def test_every_form_parses(text: str, expected: Question) -> None:
    got = parse_question(text)
    assert got == expected
    assert got.text == text


@pytest.mark.parametrize(
    ("phrase", "relation"),
    [
        ("on", R.ON), ("on top of", R.ON), ("in", R.ON), ("inside", R.ON), ("above", R.ON), ("under", R.BELOW),
        ("below", R.BELOW), ("beneath", R.BELOW), ("left of", R.LEFT), ("to the left of", R.LEFT),
        ("on the right of", R.RIGHT), ("right of", R.RIGHT), ("in front of", R.IN_FRONT_OF), ("behind", R.BEHIND),
        ("next to", R.NEXT_TO), ("beside", R.NEXT_TO),
    ],
)  # fmt: skip
def test_each_relation_phrase(phrase: str, relation: R) -> None:
    assert RELATION_WORDS[phrase] is relation
    assert parse_question(f"Is the cup {phrase} the box?").relation is relation


def test_next_to_is_lateral_or_depth_adjacency() -> None:
    assert R.NEXT_TO.directed == ("left", "right", "in_front_of", "behind")
    assert R.ON.directed == ("on",) and R.BELOW.directed == ("below",)


def test_every_verb_phrase_names_a_vocabulary_verb() -> None:
    from semantic_map.vocabulary import load_tabletop_vocabulary

    verbs = load_tabletop_vocabulary().verbs
    assert set(VERB_WORDS.values()) == set(verbs)  # each verb can be asked for
    for phrase, verb in VERB_WORDS.items():
        assert parse_question(f"Which objects can be {phrase}?").subject.verbs == (verb,)


def test_both_voices_read_the_same_verbs() -> None:
    from semantic_map.vocabulary import load_tabletop_vocabulary
    from semantic_map.web.grammar import ACTIVE_VERB_WORDS

    assert set(ACTIVE_VERB_WORDS.values()) == set(load_tabletop_vocabulary().verbs)
    assert len(ACTIVE_VERB_WORDS) == len(VERB_WORDS)  # one table: every participle has its base form
    for phrase, verb in ACTIVE_VERB_WORDS.items():
        assert parse_question(f"Which objects can I {phrase}?").subject.verbs == (verb,)
        assert parse_question(f"Can the robot {phrase} the cup?").subject.verbs == (verb,)


def test_json_form_of_a_parse() -> None:
    doc = parse_question("Are there two soft balls behind the box?").to_json_dict()
    assert doc == {
        "text": "Are there two soft balls behind the box?",
        "kind": "yes_no",
        "subject": {"noun": "ball", "adjectives": ["soft"], "verbs": []},
        "relation": "behind",
        "reference": {"noun": "box", "adjectives": [], "verbs": []},
        "asked": "first",
        "count": 2,
        "every": False,
    }


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("Is the ball purple?", "'purple' is not a noun, adjective, relation or question word.*expected a relation"),
        ("", "empty query"),
        ("Dog that is on the box?", "'dog' is not a noun"),
        ("Where did the ball go?", "'where' is not a noun.*expected a question word"),
        ("Which objects can be pushed?", "the sentence ends; expected a direction after it"),
        ("Which objects can be eaten?", "expected a verb after 'can be'"),
        ("Is the ball on?", "the sentence ends; expected an object after the relation"),
        ("Cup that is far from the box?", "'far' is not a noun.*expected a relation, 'can be'"),
        ("What is?", "the sentence ends; expected an object or a relation after 'is'"),
        ("Is on what?", "'on' cannot stand here; expected an object after 'is'"),
        ("Is the ball on the box behind the plate?", "'behind' cannot stand here; expected one relation per"),
        ("What can I push?", "the sentence ends; expected a direction after it"),
        ("Can I eat the ball?", "'eat' is not a noun.*expected a verb after 'can'"),
        ("How many cups are purple?", "'purple' is not a noun.*expected the end of the question"),
        ("Which is taller, the cup or the box?", "'taller' is not a noun"),
        ("Is the ball not purple?", "'purple' is not a noun.*expected a relation"),
        ("Which is the object?", "the sentence ends; expected a relation at the end"),
        ("Which objects are not on the box?", "'not' negates an adjective only.*expected an object or a relation"),
    ],
)
def test_bad_sentences_are_refused_on_one_line(text: str, match: str) -> None:
    with pytest.raises(InputError, match=match) as err:
        parse_question(text)
    message = str(err.value)
    assert "\n" not in message and message.endswith(SUPPORTED)


def test_structures_check_their_fields() -> None:
    with pytest.raises(InputError, match="unknown noun 'dog'"):
        Description("dog")
    with pytest.raises(InputError, match="unknown adjective 'purple'"):
        Description("ball", ("purple",))
    with pytest.raises(InputError, match="unknown verb 'eat'"):
        Description("ball", verbs=("eat",))
    with pytest.raises(InputError, match="both or neither"):
        Question(OBJ, ANY, R.ON, None)
    with pytest.raises(InputError, match="only a yes/no question counts"):
        Question(OBJ, ANY, count=2)
    with pytest.raises(InputError, match="'every'"):
        Question(COUNT, D("ball"), every=True)


def test_the_top_level_api_is_the_grammar_loaded_on_first_use() -> None:
    import subprocess
    import sys

    code = (
        "import sys, semantic_map\n"
        "assert 'semantic_map.web' not in sys.modules, 'import semantic_map loaded the web'\n"
        "from semantic_map import Answer, Question, answer_question, parse_question\n"
        "import semantic_map.web as w\n"
        "assert (Answer, Question, answer_question, parse_question) == "
        "(w.Answer, w.Question, w.answer_question, w.parse_question)\n"
        "assert parse_question('Are there two balls?').count == 2\n"
        "try:\n    semantic_map.no_such_name\nexcept AttributeError as e:\n    print(e)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False)
    assert r.returncode == 0, r.stderr
    assert "has no attribute 'no_such_name'" in r.stdout
