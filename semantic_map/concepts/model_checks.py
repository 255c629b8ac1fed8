"""Checks of one model of a model file (:meth:`ConceptModel.to_dict` output) before it is rebuilt.

A model file is data a user can edit, so its numbers are checked where they enter: hyperparameters of
the right type (``kappa: "0.4"`` is no number), counts finite and >= 0, and the counts consistent with
how one-vs-rest training makes them — every exemplar is a positive or a negative of each class, so
``n_pos + n_neg`` and ``count_pos + count_neg`` are the same for every class, and not all zero.
Every problem is a :class:`~semantic_map.errors.DataFormatError` naming the field.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..bounds import finite_number
from ..errors import DataFormatError, InputError

__all__ = ["check_model_doc"]

_NUMBERS = ("lam", "delta", "kappa", "acceptance")
_OPTIONAL_NUMBERS = ("prior",)
_FLAGS = ("constrained",)
_CHOICES = ("constraint_positives", "occurrence_mode")
_FIELDS = ("hyperparameters", "classes", "features", "count_pos", "count_neg", "n_pos", "n_neg")


def check_model_doc(doc: Any, source: str, where: str, known_hyperparameters: set[str]) -> None:
    """Raise DataFormatError (field ``where.<key>``) unless ``doc`` is a well-formed, consistent model."""
    if not isinstance(doc, Mapping):
        raise DataFormatError(source, where, f"expected a JSON object (a model), got {type(doc).__name__}")
    for key in _FIELDS:
        if key not in doc:
            raise DataFormatError(source, f"{where}.{key}", "missing")
    _check_hyperparameters(doc["hyperparameters"], source, f"{where}.hyperparameters", known_hyperparameters)
    classes = _names(doc["classes"], source, f"{where}.classes")
    features = _names(doc["features"], source, f"{where}.features")
    shape = (len(classes), len(features))
    tables = {key: _counts(doc[key], shape, source, f"{where}.{key}") for key in ("count_pos", "count_neg")}
    totals = {key: _counts(doc[key], shape[:1], source, f"{where}.{key}") for key in ("n_pos", "n_neg")}
    _check_consistent(tables["count_pos"], tables["count_neg"], totals["n_pos"], totals["n_neg"], classes,
                      features, source, where)  # fmt: skip


def _check_hyperparameters(hp: Any, source: str, where: str, known: set[str]) -> None:
    if not isinstance(hp, Mapping):
        raise DataFormatError(source, where, f"expected a JSON object, got {type(hp).__name__}")
    for name, value in hp.items():
        field = f"{where}.{name}"
        if name not in known:
            raise DataFormatError(source, field, f"unknown hyperparameter; expected only {', '.join(sorted(known))}")
        if name in _NUMBERS and (isinstance(value, bool) or not isinstance(value, int | float)):
            raise DataFormatError(source, field, f"expected a number, got {value!r}")
        if name in _OPTIONAL_NUMBERS and value is not None and (
            isinstance(value, bool) or not isinstance(value, int | float)
        ):
            raise DataFormatError(source, field, f"expected a number or null, got {value!r}")
        if name in _FLAGS and not isinstance(value, bool):
            raise DataFormatError(source, field, f"expected true or false, got {value!r}")
        if name in _CHOICES and not isinstance(value, str):
            raise DataFormatError(source, field, f"expected a string, got {value!r}")


def _names(value: Any, source: str, field: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise DataFormatError(source, field, "expected a list of names")
    return tuple(value)


def _counts(value: Any, shape: tuple[int, ...], source: str, field: str) -> np.ndarray:
    """A table of counts of ``shape``: nested lists of finite numbers >= 0."""
    rows = value if len(shape) == 2 else [value]
    n_rows, n_cols = (shape[0], shape[1]) if len(shape) == 2 else (1, shape[0])
    if not isinstance(rows, list) or len(rows) != n_rows:
        raise DataFormatError(source, field, f"expected {'x'.join(map(str, shape))} counts")
    out = np.empty((n_rows, n_cols), dtype=np.float64)
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != n_cols:
            raise DataFormatError(source, field, f"expected {'x'.join(map(str, shape))} counts")
        for j, v in enumerate(row):
            entry = f"[{i}][{j}]" if len(shape) == 2 else f"[{j}]"
            try:
                out[i, j] = finite_number(v, f"entry {entry}", low=0.0, what="a count")
            except InputError as exc:
                raise DataFormatError(source, field, f"{exc}; retrain the model or restore the file") from exc
    return out if len(shape) == 2 else out[0]


def _check_consistent(count_pos: np.ndarray, count_neg: np.ndarray, n_pos: np.ndarray, n_neg: np.ndarray,
                      classes: tuple[str, ...], features: tuple[str, ...], source: str, where: str) -> None:
    if not classes:
        return
    n = n_pos + n_neg
    if not np.any(n > 0):
        raise DataFormatError(source, f"{where}.n_pos", "the model has no training exemplars (every n_pos + n_neg "
                              "is 0); retrain it")  # fmt: skip
    ref = _most_common(n[:, None])
    odd = np.flatnonzero(n != n[ref])
    if odd.size:
        k = int(odd[0])
        raise DataFormatError(
            source, f"{where}.n_pos", f"n_pos + n_neg counts the training exemplars, the same for every class; "
            f"got {n[ref]:g} for {classes[ref]!r} but {n[k]:g} for {classes[k]!r}; retrain the model"
        )
    total = count_pos + count_neg
    if features and not np.any(total > 0):
        raise DataFormatError(source, f"{where}.count_pos", "all counts are zero: the exemplars hold no feature; "
                              "retrain the model")  # fmt: skip
    ref = _most_common(total)
    differ = np.argwhere(total != total[ref])
    if differ.size:
        k, f = (int(v) for v in differ[0])
        raise DataFormatError(
            source, f"{where}.count_pos",
            f"count_pos + count_neg of class {classes[k]!r} differ from those of class {classes[ref]!r} (feature "
            f"{features[f]!r}: {total[k, f]:g} vs {total[ref, f]:g}); every exemplar counts once for each class, "
            "as a positive or a negative — retrain the model",
        )
    empty = np.flatnonzero((n_pos == 0) & (count_pos.sum(axis=1) > 0))
    if empty.size:
        k = int(empty[0])
        raise DataFormatError(source, f"{where}.n_pos", f"class {classes[k]!r} has positive counts but no positive "
                              "exemplar (n_pos 0); retrain the model")  # fmt: skip


def _most_common(rows: np.ndarray) -> int:
    """The index of the row that most rows equal (the first such)."""
    same = (rows[:, None, :] == rows[None, :, :]).all(axis=2).sum(axis=1)
    return int(np.argmax(same))
