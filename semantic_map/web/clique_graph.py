"""The concept web as a graph: the cliques inference uses, after the significance test (edges, counts, networkx).

The functions behind :meth:`ConceptWeb.edges`, :meth:`ConceptWeb.clique_counts` and
:meth:`ConceptWeb.to_networkx`. An edge is a non-zero entry of a clique table the per-scene hybrid MRF uses
(:meth:`ConceptWeb.clique_tables`) between two concepts, so the graph is the web inference runs on.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .training_labels import AXES

if TYPE_CHECKING:
    from .concept_web import ConceptWeb

__all__ = ["clique_counts", "edges", "to_networkx"]


def edges(web: ConceptWeb, relation_exclusion: bool = True) -> list[dict[str, Any]]:
    """The cliques of the web inference uses, after the significance test: ``{"source", "target", "kind",
    "directed", "count", "pmi"}`` per non-zero entry of the clique tables (:meth:`ConceptWeb.clique_tables`) between
    two concepts. ``pmi`` is the log-potential of both concepts active (for a verb, ``pmi_inactive`` that
    of the verb not active); ``count`` the training co-occurrences (0 for a learned exclusion: a relation
    never seen with a noun although chance expects it, as anything on a ball). Kinds: ``noun-adjective``,
    ``noun-verb``, ``adjective-verb`` (undirected), ``first-noun`` (noun -> relation) and ``second-noun``
    (relation -> noun) of the directed relation cliques, and ``relation-relation`` (undirected, the
    learned exclusion of stacked and beside; with ``relation_exclusion``, as :class:`HybridMRF`'s
    default). A table whose entries all failed the test is no clique and gives no edge."""
    web._check()
    voc = web.vocabulary
    tables = web.clique_tables()
    out: list[dict[str, Any]] = []
    na = web.noun_adjective_counts_
    for k, pair in enumerate(voc.adjective_pairs):
        t = tables.noun_adjective[k]
        for i, n in enumerate(web.nouns_):
            for st, a in enumerate(pair):
                if t[i, st] != 0.0:
                    out.append(_edge(n, a, "noun-adjective", False, na[i, web.adjectives_.index(a)], t[i, st]))
    nv, av = web.noun_verb_counts_, web.adjective_verb_counts_
    for v, verb in enumerate(web.verbs_):
        t = tables.noun_verb[v]
        for i, n in enumerate(web.nouns_):
            if t[i].any():
                out.append(_edge(n, verb, "noun-verb", False, nv[i, v], t[i, 0], t[i, 1]))
        for k, pair in enumerate(voc.adjective_pairs):
            t = tables.adjective_verb[v][k]
            for st, a in enumerate(pair):
                if t[st].any():
                    count = av[web.adjectives_.index(a), v]
                    out.append(_edge(a, verb, "adjective-verb", False, count, t[st, 0], t[st, 1]))
    for axis, (first, second) in tables.relation_pair.items():
        counts = web.axis_triple_counts_[axis]
        for st, rel in enumerate(AXES[axis]):
            for i, n in enumerate(web.nouns_):
                if first[i, st] != 0.0:
                    out.append(_edge(n, rel, "first-noun", True, counts[i, st, :].sum(), first[i, st]))
                if second[st, i] != 0.0:
                    out.append(_edge(rel, n, "second-noun", True, counts[:, st, i].sum(), second[st, i]))
    if relation_exclusion:
        for axis, pot in web._exclusion_potentials().items():
            joint = web.vertical_joint_counts_[axis]
            for sv, rv in enumerate(AXES["vertical"]):
                for sh, rh in enumerate(AXES[axis]):
                    if pot[sv, sh] != 0.0:
                        out.append(_edge(rv, rh, "relation-relation", False, joint[sv, sh], pot[sv, sh]))
    return out


def clique_counts(web: ConceptWeb, relation_exclusion: bool = True) -> dict[str, int]:
    """How many cliques of each kind the web inference uses holds (:meth:`edges`): ``{"noun_adjective",
    "noun_verb", "adjective_verb", "noun_relation", "relation_relation"}`` (noun_relation counts both
    directed clique nodes, first noun -> relation and relation -> second noun)."""
    kinds = {
        "noun-adjective": "noun_adjective",
        "noun-verb": "noun_verb",
        "adjective-verb": "adjective_verb",
        "first-noun": "noun_relation",
        "second-noun": "noun_relation",
        "relation-relation": "relation_relation",
    }
    out = dict.fromkeys(dict.fromkeys(kinds.values()), 0)
    for e in edges(web, relation_exclusion):
        out[kinds[e["kind"]]] += 1
    return out


def to_networkx(web: ConceptWeb, relation_exclusion: bool = True) -> Any:
    """The web inference uses as a ``networkx.DiGraph`` (the cliques of :meth:`edges`, after the
    significance test): nodes carry ``kind`` and ``count``; an undirected clique is stored as two arcs
    with ``directed=False``; relation cliques are single arcs (first noun -> relation, relation -> second
    noun) with ``directed=True``. Edge attributes: ``kind``, ``count``, ``pmi``, ``energy`` (= -pmi) and,
    for verb cliques, ``pmi_inactive``."""
    import networkx as nx

    web._check()
    g = nx.DiGraph()
    for i, n in enumerate(web.nouns_):
        g.add_node(n, kind="noun", count=float(web.noun_counts_[i]))
    for j, a in enumerate(web.adjectives_):
        g.add_node(a, kind="adjective", count=float(web.adjective_adjective_counts_[j, j]))
    for j, v in enumerate(web.verbs_):
        g.add_node(v, kind="verb", count=float(web.noun_verb_counts_[:, j].sum()))
    for r, rel in enumerate(web.relations_):
        g.add_node(rel, kind="relation", count=float(web.relation_triple_counts_[:, r, :].sum()))
    for e in edges(web, relation_exclusion):
        keys = ("kind", "directed", "count", "pmi", "pmi_inactive")
        attrs = {k: e[k] for k in keys if k in e}
        attrs["energy"] = -e["pmi"]
        g.add_edge(e["source"], e["target"], **attrs)
        if not e["directed"]:
            g.add_edge(e["target"], e["source"], **attrs)
    return g

def _edge(
    a: str, b: str, kind: str, directed: bool, count: float, pmi: float, pmi_inactive: float | None = None
) -> dict[str, Any]:
    out = {"source": a, "target": b, "kind": kind, "directed": directed, "count": float(count), "pmi": float(pmi)}
    if pmi_inactive is not None:
        out["pmi_inactive"] = float(pmi_inactive)
    return out
