"""The one error family of semantic_map.

Every error a caller can provoke with bad input is a :class:`SemanticMapError`. Messages name the bad
value, what was expected and what to do. Subpackages add their own subclass (one error type per layer).
"""

from __future__ import annotations

__all__ = [
    "BagError",
    "DataFormatError",
    "InputError",
    "MissingExtraError",
    "ModelError",
    "SemanticMapError",
    "SimulationError",
    "UnknownLabelError",
    "VocabularyError",
]


class SemanticMapError(Exception):
    """Base class of every error semantic_map raises on purpose."""


class InputError(SemanticMapError, ValueError):
    """A value handed to the library is out of its domain (NaN position, negative radius, ...)."""


class VocabularyError(SemanticMapError):
    """A name is not in the vocabulary, or two vocabularies disagree."""


class UnknownLabelError(VocabularyError, KeyError):
    """A label is not an object type (or concept) of the vocabulary."""

    def __init__(self, label: str, kind: str, suggestions: list[str]) -> None:
        self.label = label
        self.kind = kind
        self.suggestions = suggestions
        hint = f"; nearest names: {', '.join(suggestions)}" if suggestions else ""
        super().__init__(
            f"unknown {kind} {label!r}{hint}; use a name of the vocabulary, map it with a label map, "
            "or pass unknown='count' to count it instead of failing"
        )

    def __str__(self) -> str:  # KeyError would repr() the message
        return str(self.args[0])


class DataFormatError(SemanticMapError):
    """A dataset, model or map file is malformed: names the file and the field."""

    def __init__(self, path: str, field: str, problem: str) -> None:
        self.path = path
        self.field = field
        self.problem = problem
        super().__init__(f"{path}: field {field!r}: {problem}")


class ModelError(SemanticMapError):
    """A model is not fitted, or does not fit the data or vocabulary it is used with."""


class BagError(SemanticMapError):
    """A rosbag cannot be read, lacks what is needed, or cannot be written."""


class SimulationError(SemanticMapError):
    """A simulated world cannot be built, stepped or rendered."""


class MissingExtraError(SemanticMapError, ImportError):
    """An optional dependency is not installed: names the extra that brings it (see ``semantic_map.extras``).

    Also an :class:`ImportError`, so ``except ImportError`` around an optional import still catches it.
    """

    def __init__(self, extra: str, what: str) -> None:
        self.extra = extra
        self.what = what
        super().__init__(f"{what!r} needs the {extra} extra: pip install 'semantic-map[{extra}]'")
