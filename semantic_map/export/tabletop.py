"""A tabletop scene's interpretation (:class:`~semantic_map.web.interpret.SceneInterpretation`) as a graph.

``interpretation_to_networkx(interp)`` is a ``networkx.MultiDiGraph``: one node ``object/<id>`` per scene object
(``kind="object"``, ``noun`` and ``noun_belief`` — the MAP noun and its belief —, ``noun_beliefs`` {noun: p},
``adjectives`` (the active adjective of each pair) with ``adjective_beliefs``, ``verbs`` (the active ones) and
``verb_beliefs`` {verb: P(active)}), and one edge (keyed by its axis) per decided spatial relation ``a -> b``
read "a RELATION b" (``kind="relation"``, ``relation``, ``axis``, ``belief``, ``beliefs`` over the axis'
three states as read "a STATE b"). Pairs whose axis decides "neither" have no edge. Write it with the
GraphML or node-link writers of :mod:`.writers` (``graphml_ready`` / ``node_link_text``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["interpretation_to_networkx"]


def interpretation_to_networkx(interp: Any) -> nx.MultiDiGraph:
    """The objects (noun and adjective beliefs) and the decided relations (with beliefs) of ``interp``."""
    import networkx as nx

    g = nx.MultiDiGraph(format="semantic_map.scene_graph/1", converged=bool(interp.converged),
                   iterations=int(interp.iterations), use_web=bool(interp.use_web))  # fmt: skip
    for o in interp.objects:
        attrs: dict[str, Any] = {
            "kind": "object", "id": int(o.id), "noun": o.noun, "noun_belief": float(o.noun_beliefs[o.noun]),
            "noun_beliefs": dict(o.noun_beliefs), "adjectives": tuple(o.adjectives),
            "adjective_beliefs": tuple(float(b) for b in o.adjective_beliefs),
        }  # fmt: skip
        if o.verb_beliefs:
            attrs["verbs"] = tuple(o.verbs)
            attrs["verb_beliefs"] = dict(o.verb_beliefs)
        g.add_node(f"object/{o.id}", **attrs)
    for r in interp.relations:
        if r.value == "neither":
            continue
        # a relation reading is "first VALUE second"; an edge reads source RELATION target
        g.add_edge(f"object/{r.first}", f"object/{r.second}", key=r.axis, kind="relation", relation=r.value,
                   axis=r.axis, belief=float(r.belief), beliefs=dict(r.beliefs))  # fmt: skip
    return g
