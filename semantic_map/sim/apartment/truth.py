"""The ground truth of an apartment as place files (``semantic_map.place/1``, docs/formats.md).

One place per room (offices and kitchens, or a home's rooms, in the vocabulary of the apartment's kind; the
corridor holds no objects and is no place), in map-frame coordinates, with the room's floor polygon
(counter-clockwise) and split ``test``.
Objects keep their layout ids and recorded order; groups are numbered per room.

``write_truth(apartment, path)``: a path ending in ``.json`` gets one file holding the list of places;
any other path is a folder that gets one ``<place_id>.json`` per room. ``read_truth`` reads either back
(in the office/kitchen vocabulary, or the home one when the places need it).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from ...atomic import atomic_write_text
from ...errors import DataFormatError, InputError
from ...places_dataset import load_places, place_from_dict, place_to_dict
from ...records import LabelledPlace
from ...vocabulary import PlacesVocabulary, load_vocabulary
from .floorplan import Apartment

__all__ = ["read_truth", "truth_places", "write_truth"]


def truth_places(apartment: Apartment) -> list[LabelledPlace]:
    """The rooms of ``apartment`` as labelled places (room order: offices, then kitchens)."""
    return [r.place for r in apartment.rooms]


def write_truth(apartment: Apartment, path: str | os.PathLike[str]) -> list[Path]:
    """Write the truth (see the module docstring); returns the files written."""
    p = Path(path)
    places = truth_places(apartment)
    vocab = load_vocabulary(apartment.params.kind.vocabulary)
    if p.suffix.lower() == ".json":
        if p.is_dir():
            raise InputError(f"--truth {str(p)!r} is a folder; give a .json file or a folder without the suffix")
        text = json.dumps([place_to_dict(pl, vocab) for pl in places], indent=1) + "\n"
        atomic_write_text(p, text)
        return [p]
    if p.exists() and not p.is_dir():
        raise InputError(f"--truth {str(p)!r} exists and is no folder; a truth file must end in .json")
    p.mkdir(parents=True, exist_ok=True)
    out = []
    for pl in places:
        f = p / f"{pl.place_id}.json"
        atomic_write_text(f, json.dumps(place_to_dict(pl, vocab), indent=1) + "\n")
        out.append(f)
    return out


def read_truth(path: str | os.PathLike[str]) -> list[LabelledPlace]:
    """The places of a truth file (a JSON list) or folder written by :func:`write_truth`."""
    try:
        return _read_truth(Path(path), load_vocabulary("places"))
    except DataFormatError:
        try:
            return _read_truth(Path(path), load_vocabulary("home"))
        except DataFormatError:
            pass
        raise


def _read_truth(p: Path, vocab: PlacesVocabulary) -> list[LabelledPlace]:
    if p.is_dir():
        return load_places(p, vocab)
    text = p.read_text(encoding="utf-8")
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise DataFormatError(str(p), "<document>", f"not valid JSON: {exc}") from None
    if not isinstance(doc, list):
        raise DataFormatError(str(p), "<document>", "expected a list of place documents")
    return [place_from_dict(d, f"{p}[{i}]", vocab) for i, d in enumerate(doc)]
