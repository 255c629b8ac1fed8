"""The concept detectors' per-family options: the reconstruction's choices over the paper's thresholds.

:data:`FAMILY_DEFAULTS` is what :class:`~semantic_map.web.evidence.ConceptDetectors` uses when its ``families``
argument is not given; each entry is the keyword arguments of one family's detector, and the comment above it
gives the reason and the development figures for each choice.
"""

from __future__ import annotations

from typing import Any

__all__ = ["FAMILY_DEFAULTS"]

#: Per-family detector options of the reconstruction over the paper's thresholds (mu 0.1 / -0.1, sigma2
#: 0.055, kept everywhere). Entity and effect features: each dimension's mean -/+ 2 standard deviations map
#: onto [-1, 1], and values are winsorised at -/+ 1.5 standard deviations (clip 0.75): an object measured
#: in a cluttered scene (occluded, stacked, its segment clipped) has a few wild dimensions, which would
#: otherwise decide its distances; a min-max range is worse still, as near-constant training dimensions
#: turn every new value into an outlier. Spatial features: min-max onto [-1, 1]; '+'/'-' read one-sided ("at least this
#: far to the left"); a '0' needs a variance <= 0.03 (a loosely spread cross-axis offset is no requirement); the
#: calibration's slope penalty is l2 = 1e-6: members and non-members of a relation are (nearly) separable on the
#: projective distance, and the default penalty (0.01) flattens the law so far that its 50 % point falls inside the
#: members ("left" only from 12 cm, when no training non-member stands more than 3 cm aside); nearly unpenalised, the
#: law steps where the members end and the non-members begin.
#: Relation prototypes also standardise their distance (``standardise``: each relevant dimension's difference over
#: the concept's own standard deviation, a diagonal Mahalanobis distance): a stack lies within 2 cm horizontally
#: while its height offset spreads over 10 cm, and in plain Euclidean units a tall object standing 9 cm beside a
#: flat one was nearer "on" than any training non-member (development seeds 100-109, realistic: relations 98.2 %
#: -> 99.3 % with the web, 96.0 % -> 99.2 % for the prototypes alone).
#: Nouns share one calibration law (``shared_calibration``): with a law per noun, an object seen badly in a
#: cluttered scene (a thin cylinder of a few hundred points, a box whose top is hidden under a cup) lies far
#: from every prototype, and the noun with the flattest law — the one whose training members spread widest,
#: the tools — then wins although another prototype is nearer; a shared law keeps the nearest prototype the most
#: probable noun. Development seeds 100-109 (realistic, 663 objects), with ``azimuth="none"``: nouns 645 -> 650
#: (web) and 647 -> 652 (prototypes alone), queries 2907 -> 2921 and 2907 -> 2923 of 3000; the clean regime
#: (seeds 100-104) 324 -> 325 of 325.
#: Nouns are told apart by a discriminative classifier (``"classifier": "logistic"``,
#: :class:`~semantic_map.web.logistic_detector.LogisticDetector`: multinomial logistic regression on z-scored
#: features), not by prototype distances: in the robot regime the prototypes of objects measured alone miss
#: unseen instances seen in clutter (a cylinder seen from above called a box, a tall box a cup). Development
#: seeds 101-106 (robot regime, 280 hosted objects, 265 in a percept of their own), nouns of the objects in a
#: percept of their own: 255 (prototypes, shared law) -> 265 (logistic, C = 1). A family dict without
#: ``"classifier"`` is the prototype detector (the options above, e.g. ``{"normalisation": "two_sigma", "clip":
#: 0.75, "shared_calibration": True}``, the former noun default).
FAMILY_DEFAULTS: dict[str, dict[str, Any]] = {
    "nouns": {"classifier": "logistic", "C": 1.0},
    "adjectives": {"classifier": "logistic", "C": 1.0},
    "verbs": {"normalisation": "two_sigma", "clip": 0.75},
    "relations": {
        "normalisation": "minmax",
        "clip": 2.0,
        "one_sided": True,
        "sigma2_zero": 0.03,
        "l2": 1e-6,
        "standardise": True,
    },
}
