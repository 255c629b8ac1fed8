"""The grammar's word tables (semantic_map.web.lexicon)."""

from __future__ import annotations

from semantic_map.vocabulary import load_tabletop_vocabulary
from semantic_map.web import grammar, lexicon


def test_no_grammar_word_is_a_noun_or_an_adjective() -> None:
    # the grammar reads a word it does not know as a noun or adjective and names it when it refuses a
    # sentence; a word of both kinds would be read one way in one rule and the other way in the next
    voc = load_tabletop_vocabulary()
    content = set(voc.nouns) | {f"{n}s" for n in voc.nouns} | {a for pair in voc.adjective_pairs for a in pair}
    assert not lexicon.GRAMMAR_WORDS & content


def test_every_phrase_word_is_a_grammar_word() -> None:
    for table in (lexicon.RELATION_WORDS, lexicon.VERB_WORDS, lexicon.ACTIVE_VERB_WORDS, lexicon.SHOW, lexicon.THERE):
        for phrase in table:
            assert set(phrase.split()) <= lexicon.GRAMMAR_WORDS, phrase


def test_directed_verbs_take_every_direction() -> None:
    verbs = set(lexicon.VERB_WORDS.values())
    for stem in ("push", "move"):
        assert {f"{stem}_{d}" for d in ("left", "right", "forward", "backward")} <= verbs
    assert "pushed" not in lexicon.VERB_WORDS  # a push needs its direction


def test_grammar_reexports_the_tables() -> None:
    for name in lexicon.__all__:
        assert getattr(grammar, name) is getattr(lexicon, name)
