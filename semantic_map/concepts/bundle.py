"""Model files: both variants (distinctiveness-only, constrained) of both layers, with provenance.

File format ``semantic_map.models/1`` (JSON)::

    {"format": "semantic_map.models/1", "library_version", "vocabulary_digest", "default_variant",
     "provenance": {"command", "data": {"digest", "places": [...], "n_group_exemplars"}, "parameters"},
     "variants": {"constrained": {"concepts": <model>, "places": <model>}, "distinctiveness": {...}}}

where <model> is :meth:`ConceptTables.to_dict` (hyperparameters and sufficient statistics).
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from .._version import __version__
from ..atomic import atomic_write_text
from ..errors import DataFormatError, InputError, ModelError
from ..jsonio import loads, read_text_file
from ..records import LabelledPlace
from ..vocabulary import PlacesVocabulary, load_places_vocabulary, vocabulary_for_digest
from .model_checks import check_model_doc
from .place_rule import TypicalPlaceRule
from .tables import HYPERPARAMETERS, ConceptTables, Decision
from .training import TrainParams, evidence_types, group_exemplars, place_training_exemplars, train_layers

__all__ = [
    "MODELS_FORMAT",
    "SHIPPED_MODELS",
    "VARIANTS",
    "ModelBundle",
    "ModelSet",
    "data_digest",
    "load_model_set",
    "load_models",
    "resolve_model_path",
    "shipped_models_path",
    "train_model_set",
]

MODELS_FORMAT = "semantic_map.models/1"
VARIANTS = ("distinctiveness", "constrained")
# Shipped model files by name (copies of place_models/<name>.json inside the package).
SHIPPED_MODELS = {"office_kitchen": "office_kitchen.json", "home": "home.json"}


@dataclass(frozen=True)
class ModelBundle:
    """One variant: the concept layer (object types -> concepts) and the place layer (concepts -> types)."""

    concepts: ConceptTables  # a ConceptModel when trained here, plain tables when loaded from a file
    places: ConceptTables
    variant: str
    vocabulary_digest: str
    place_rule: TypicalPlaceRule | None = None  # None: the paper's one-vs-rest rule

    def decide_place(self, counts: Any) -> Decision:
        """The place decision for a room's concept counts (by ``place_rule``)."""
        if self.place_rule is None:
            return self.places.decide(counts)
        return self.place_rule.decide(self.places, counts)


@dataclass(frozen=True)
class ModelSet:
    """What a model file holds: every variant, and where it came from."""

    variants: dict[str, ModelBundle]
    vocabulary_digest: str
    default_variant: str = "constrained"
    provenance: dict[str, Any] = field(default_factory=dict)

    @property
    def vocabulary(self) -> PlacesVocabulary:
        """The shipped vocabulary the models were trained on."""
        vocab = vocabulary_for_digest(self.vocabulary_digest)
        if vocab is None:
            raise ModelError(f"no shipped vocabulary has the digest {self.vocabulary_digest}; retrain the model")
        return vocab

    @property
    def place_types(self) -> tuple[str, ...]:
        """The place types the place layer was trained on (all of the vocabulary's, or a subset)."""
        return self.bundle().places.classes_

    def bundle(self, variant: str | None = None) -> ModelBundle:
        name = variant or self.default_variant
        if name not in self.variants:
            raise ModelError(f"model variant {name!r} not in this file; it has {sorted(self.variants)}")
        return self.variants[name]

    def to_json(self) -> str:
        doc = {
            "format": MODELS_FORMAT,
            "library_version": __version__,
            "vocabulary_digest": self.vocabulary_digest,
            "default_variant": self.default_variant,
            "provenance": self.provenance,
            "variants": {
                name: {"concepts": b.concepts.to_dict(), "places": b.places.to_dict(),
                       **({"place_rule": b.place_rule.to_dict()} if b.place_rule is not None else {})}
                for name, b in sorted(self.variants.items())
            },
        }
        return json.dumps(doc, indent=1, sort_keys=True) + "\n"

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the model file atomically."""
        atomic_write_text(path, self.to_json())

    @classmethod
    def from_json(
        cls, text: str, source: str = "<models>", vocab: PlacesVocabulary | None = None
    ) -> ModelSet:
        doc = loads(text, source)
        if not isinstance(doc, dict):
            raise DataFormatError(source, "<document>", "expected a JSON object")
        if doc.get("format") != MODELS_FORMAT:
            raise DataFormatError(
                source, "format", f"expected {MODELS_FORMAT!r}, got {doc.get('format')!r}; retrain the model"
            )
        for key in ("vocabulary_digest", "variants", "default_variant"):
            if key not in doc:
                raise DataFormatError(source, key, "missing")
        if vocab is None:
            vocab = vocabulary_for_digest(str(doc["vocabulary_digest"])) or load_places_vocabulary()
        if doc["vocabulary_digest"] != vocab.digest:
            raise DataFormatError(
                source,
                "vocabulary_digest",
                f"the model was trained on another vocabulary ({doc['vocabulary_digest']}, this package has "
                f"{vocab.digest}); retrain it with `semantic-map train places`",
            )
        provenance = doc.get("provenance", {})
        if not isinstance(provenance, dict):
            raise DataFormatError(source, "provenance", f"expected a JSON object, got {provenance!r}")
        if not isinstance(doc["variants"], dict) or not doc["variants"]:
            raise DataFormatError(source, "variants", "expected a JSON object of variant name -> layers")
        known = set(HYPERPARAMETERS)
        variants: dict[str, ModelBundle] = {}
        for name, layers in doc["variants"].items():
            if not isinstance(layers, dict):
                raise DataFormatError(source, f"variants.{name}", "expected a JSON object with 'concepts' and 'places'")
            models = {}
            for layer, classes, features in (
                ("concepts", vocab.concepts, vocab.object_types),
                ("places", vocab.place_types, vocab.concepts),
            ):
                where = f"variants.{name}.{layer}"
                if layer not in layers:
                    raise DataFormatError(source, where, "missing")
                check_model_doc(layers[layer], source, where, known)
                try:
                    model = ConceptTables.from_dict(layers[layer])
                except InputError as exc:  # a hyperparameter out of its range
                    raise DataFormatError(source, f"{where}.hyperparameters", str(exc)) from exc
                except (KeyError, TypeError) as exc:
                    raise DataFormatError(source, f"{where}.{exc.args[0] if exc.args else ''}", "missing") from exc
                except (ValueError, ModelError) as exc:
                    raise DataFormatError(source, where, str(exc)) from exc
                # the place layer may know only some place types (trained with --place-types)
                fits = model.classes_ == classes or (layer == "places" and set(model.classes_) <= set(classes))
                if not fits or model.feature_names_ != features:
                    raise DataFormatError(source, where, "classes/features differ from the vocabulary")
                models[layer] = model
            rule = None
            if "place_rule" in layers:
                try:
                    rule = TypicalPlaceRule.from_dict(layers["place_rule"])
                except (KeyError, TypeError, ValueError, AttributeError) as exc:
                    raise DataFormatError(source, f"variants.{name}.place_rule", str(exc)) from exc
            variants[name] = ModelBundle(models["concepts"], models["places"], name, vocab.digest, rule)
        if doc["default_variant"] not in variants:
            raise DataFormatError(source, "default_variant", f"{doc['default_variant']!r} is not a variant")
        return cls(variants, vocab.digest, doc["default_variant"], dict(provenance))


def data_digest(places: Sequence[LabelledPlace]) -> str:
    """A digest of the places' content (ids, types, splits, labels, positions, groups, concepts)."""
    h = hashlib.sha256()
    for p in sorted(places, key=lambda p: p.place_id):
        h.update(json.dumps([p.place_id, p.place_type, p.split]).encode())
        for o in p.objects:
            h.update(json.dumps([o.id, o.label, list(o.position), o.group, o.concept]).encode())
    return h.hexdigest()[:16]


def train_model_set(
    places: Sequence[LabelledPlace],
    params: TrainParams = TrainParams(),
    *,
    vocab: PlacesVocabulary | None = None,
    command: str = "",
    default_variant: str = "constrained",
) -> ModelSet:
    """Train both variants on the places of ``params.splits`` (see :func:`train_layers` for
    ``params.place_types``)."""
    vocab = vocab or load_places_vocabulary()
    variants = {}
    train = [p for p in places if p.split in params.splits]
    for name in VARIANTS:
        concepts, place_model = train_layers(places, constrained=(name == "constrained"), params=params, vocab=vocab)
        rule = None
        if params.place_rule == "typical":
            known = [p for p in train if p.place_type in place_model.classes_]
            Xp, yp = place_training_exemplars(known, concepts, params, vocab)
            rule = TypicalPlaceRule.fit(place_model, Xp, yp, params.typical_quantile, params.typical_margin,
                                        params.typical_stray_share, params.typical_unknown_stray_share,
                                        evidence_types(params, vocab))
        elif params.place_rule != "one_vs_rest":
            raise InputError(f"place_rule {params.place_rule!r} unknown; use 'one_vs_rest' or 'typical'")
        variants[name] = ModelBundle(concepts, place_model, name, vocab.digest, rule)
    _, labels = group_exemplars(train, vocab, free_standing=params.free_standing_negatives)
    provenance = {
        "command": command,
        "data": {
            "digest": data_digest(places),
            "places": sorted(p.place_id for p in train),
            "n_group_exemplars": len(labels),
        },
        "parameters": params.as_dict(),
    }
    if default_variant not in variants:
        raise InputError(f"default variant {default_variant!r} unknown; use one of {', '.join(VARIANTS)}")
    return ModelSet(variants, vocab.digest, default_variant, provenance)


def shipped_models_path(name: str = "office_kitchen") -> Path:
    """A model file that ships inside the package (a copy of place_models/<name>.json)."""
    return Path(str(resources.files("semantic_map").joinpath("data", "models", SHIPPED_MODELS[name])))


def resolve_model_path(models: str | os.PathLike[str] | None = None) -> Path:
    """The model file that ``models`` names: None is the shipped ``office_kitchen`` model, a shipped model's
    name (``office_kitchen``, ``home``) its file, anything else a path to a model file.

    A shipped name wins over a file of that name in the working directory; write ``./home`` for the file.
    Every ``models=`` argument and every ``--models`` option goes through this function.
    """
    if models is None:
        return shipped_models_path()
    if isinstance(models, str) and models in SHIPPED_MODELS:
        return shipped_models_path(models)
    p = Path(models)
    if p.is_dir():
        found = sorted(x.name for x in p.glob("*.json"))[:3]
        hint = f" (it holds {', '.join(found)})" if found else ""
        raise ModelError(f"model file {str(p)!r} is a folder{hint}; pass the model file itself, e.g. "
                         f"{str(p / 'office_kitchen.json')!r}")
    if not p.exists():
        raise ModelError(
            f"model file {str(p)!r} does not exist; train one with "
            "`semantic-map train places --data datasets/places --out place_models/office_kitchen.json`, "
            f"or give a shipped model's name ({', '.join(SHIPPED_MODELS)})"
        )
    return p


def load_model_set(path: str | os.PathLike[str] | None = None) -> ModelSet:
    """Load a model file: a shipped model's name, a path, or None (the shipped office/kitchen model)."""
    p = resolve_model_path(path)
    return ModelSet.from_json(read_text_file(p, what="model file"), str(p))


def load_models(path: str | os.PathLike[str] | None = None, variant: str | None = None) -> ModelBundle:
    """One variant of a model file (a shipped model's name or a path; default: the shipped office/kitchen
    file) — ``variant`` None is the file's default variant (constrained for the office/kitchen model)."""
    return load_model_set(path).bundle(variant)


