import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from semantic_map.concepts import ConstraintPositives, constrain, constraint_candidates, distinctive

probs = hnp.arrays(np.float64, (3, 7), elements=st.floats(0.0005, 0.9995))


@settings(max_examples=200, deadline=None)
@given(probs, probs, st.floats(0.0, 0.6))
def test_pruning_keeps_exactly_the_distinctive_entries(p_pos, p_neg, kappa):
    kept = distinctive(p_pos, p_neg, kappa)
    assert np.array_equal(kept, np.abs(p_pos - p_neg) >= kappa)


@settings(max_examples=300, deadline=None)
@given(probs, probs, st.floats(0.0, 0.6))
def test_constraint_invariants(p_pos, p_neg, kappa):
    cand = distinctive(p_pos, p_neg, kappa)
    kept = constrain(p_pos, p_neg, cand)
    assert not np.any(kept & ~cand)  # only candidates
    for c in range(p_pos.shape[0]):
        positive = cand[c] & (p_pos[c] > p_neg[c])
        # every positively contributing entry is kept
        assert np.all(kept[c][positive])
        # the constraint holds over the kept entries
        assert p_pos[c, kept[c]].sum() >= p_neg[c, kept[c]].sum() - 1e-12
        # kept negatives are the most distinctive ones: a prefix of the distinctiveness order
        neg = np.flatnonzero(cand[c] & (p_pos[c] < p_neg[c]))
        order = neg[np.argsort(-(p_neg[c, neg] - p_pos[c, neg]), kind="stable")]
        flags = kept[c, order]
        n_kept = int(flags.sum())
        assert np.all(flags[:n_kept]) and not np.any(flags[n_kept:])
        # and the next one would have broken the constraint (up to rounding: at a margin of exactly zero the sum
        # taken in another order may land on either side of it)
        if n_kept < len(order):
            nxt = order[n_kept]
            margin = p_pos[c, kept[c]].sum() - p_neg[c, kept[c]].sum()
            assert margin + p_pos[c, nxt] - p_neg[c, nxt] < 1e-12


def test_constraint_example():
    p_pos = np.array([[0.8, 0.1, 0.2, 0.3]])
    p_neg = np.array([[0.2, 0.6, 0.4, 0.3]])
    kept = constrain(p_pos, p_neg, np.ones_like(p_pos, dtype=bool))
    # margin 0.6 after the positive entry; -0.5 (entry 1) fits, -0.2 (entry 2) would not; entry 3 carries nothing
    assert kept.tolist() == [[True, True, False, False]]


@settings(max_examples=300, deadline=None)
@given(probs, probs, st.floats(0.0, 0.6))
def test_all_positives_reading_keeps_every_positive_entry_whatever_kappa(p_pos, p_neg, kappa):
    dist = distinctive(p_pos, p_neg, kappa)
    cand = constraint_candidates(p_pos, p_neg, dist, ConstraintPositives.ALL)
    kept = constrain(p_pos, p_neg, cand)
    # every positively contributing entry, distinctive or not
    assert np.array_equal(kept & (p_pos > p_neg), p_pos > p_neg)
    # negatives only among the distinctive ones
    assert not np.any(kept & (p_pos < p_neg) & ~dist)
    for c in range(p_pos.shape[0]):
        assert p_pos[c, kept[c]].sum() >= p_neg[c, kept[c]].sum() - 1e-12
    # the distinctive reading is the old one: candidates are exactly the distinctive entries
    assert np.array_equal(constraint_candidates(p_pos, p_neg, dist, "distinctive"), dist)


def test_all_positives_reading_example():
    # entry 0 positive and distinctive, entry 1 positive but below κ = 0.3, entry 2 a distinctive negative
    p_pos = np.array([[0.8, 0.35, 0.1]])
    p_neg = np.array([[0.2, 0.25, 0.75]])
    dist = distinctive(p_pos, p_neg, 0.3)
    assert dist.tolist() == [[True, False, True]]
    # distinctive reading: margin 0.6, the negative (-0.65) would break it
    assert constrain(p_pos, p_neg, dist).tolist() == [[True, False, False]]
    # all positives: margin 0.6 + 0.1 = 0.7, the negative fits
    all_pos = constraint_candidates(p_pos, p_neg, dist, ConstraintPositives.ALL)
    assert constrain(p_pos, p_neg, all_pos).tolist() == [[True, True, True]]
