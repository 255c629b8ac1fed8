from semantic_map.concepts import Decision
from semantic_map.evaluation import UNKNOWN, confusion_matrix, format_confusion, per_type_accuracy
from semantic_map.records import Outcome


def _d(label, outcome=Outcome.CLASSIFIED):
    return Decision(outcome, (label,) if label else (), label, {})


def test_confusion_matrix_against_a_hand_count():
    truth = ["kitchen", "kitchen", "kitchen", "office", "office", "bedroom", "bedroom"]
    typed = [_d("kitchen"), _d("office"), _d(None, Outcome.NOT_CLASSIFIED), _d("office"), _d("office"),
             _d(None, Outcome.NOT_CLASSIFIED), _d(None, Outcome.MULTIPLE)]
    cm = confusion_matrix(truth, typed, ["office", "kitchen"])
    # rows: the model's types first, then a type it does not know; columns: its types and unknown
    assert list(cm) == ["office", "kitchen", "bedroom"]
    assert cm == {
        "office": {"office": 2, "kitchen": 0, UNKNOWN: 0},
        "kitchen": {"office": 1, "kitchen": 1, UNKNOWN: 1},
        "bedroom": {"office": 0, "kitchen": 0, UNKNOWN: 2},
    }
    assert per_type_accuracy(cm) == {"office": 1.0, "kitchen": 1 / 3, "bedroom": 0.0}
    text = format_confusion(cm, "T")
    assert text.splitlines()[0] == "T" and "33.3%" in text and "(3/7)" in text
