"""Tables I–IV printed in the paper's layout, ours beside the paper's (seed 001, section IV).

Without true groups in the data Tables I–III cannot be scored: one line says so and only Table IV is
printed; when only some places lack them, a line names those places and Tables I–III count the others.
"""

from __future__ import annotations

from .protocol import PlacesReport

__all__ = ["PAPER", "format_tables"]

# The paper's figures (Vasudevan & Siegwart 2007): 991 objects, 19 places.
PAPER: dict[str, object] = {
    "clustering": {"singleton": 18, "fused_or_broken": 274, "correct": 699, "total": 991},
    "conceptualization": {
        "distinctiveness": {"incorrect": 3, "not_classified": 480, "multiple_acceptable": 18, "correct": 490},
        "constrained": {"incorrect": 51, "not_classified": 329, "multiple_acceptable": 65, "correct": 546},
    },
    "places": {
        "distinctiveness": {"office": [11, 11], "kitchen": [3, 8]},
        "constrained": {"office": [11, 11], "kitchen": [8, 8]},
    },
}

_CLUSTER_ROWS = (("Singleton", "singleton"), ("Fused or Broken", "fused_or_broken"), ("Correct", "correct"))
_CONCEPT_ROWS = (
    ("Incorrect", "incorrect"),
    ("Not classified", "not_classified"),
    ("Multiple acceptable", "multiple_acceptable"),
    ("Correct", "correct"),
)


def _pct(n: int, d: int) -> str:
    return f"{100.0 * n / d:7.2f}" if d else "      -"


NO_TRUTH_LINE = "no truth groups in the data: Tables I–III need them; only Table IV is scored"


def format_tables(report: PlacesReport) -> str:
    """Tables I–IV as text: for every row, our number and percentages, then the paper's."""
    if not report.groups_scored:
        return NO_TRUTH_LINE + "\n\n" + _table4(report)
    lines = []
    if report.no_truth_groups:
        n = len(report.no_truth_groups)
        lines.append(f"{n} of {len(report.results)} places have no truth groups ({', '.join(report.no_truth_groups)}): "
                     "Tables I–III count the objects of the others; Table IV scores every place")  # fmt: skip
        lines.append("")
    lines += _tables_1_to_3(report)
    lines.append("")
    return "\n".join(lines) + "\n" + _table4(report)


def _tables_1_to_3(report: PlacesReport) -> list[str]:
    paper_c = PAPER["clustering"]
    assert isinstance(paper_c, dict)
    lines = []
    total = report.clustering["total"]
    lines.append(f"TABLE I  Evaluation of the clustering algorithm (clustered with the {report.cluster_variant} model)")
    lines.append(f"{'Case':<22}{'ours':>8}{'% of ' + str(total):>11}   |{'paper':>7}{'% of 991':>10}")
    for name, key in _CLUSTER_ROWS:
        ours, theirs = report.clustering[key], paper_c[key]
        lines.append(f"{name:<22}{ours:>8}{_pct(ours, total):>11}   |{theirs:>7}{_pct(theirs, 991):>10}")
    for number, variant, title in (
        ("II", "distinctiveness", "distinctiveness only"),
        ("III", "constrained", "distinctiveness + constraint"),
    ):
        ours_t = report.conceptualization[variant]
        paper_t = PAPER["conceptualization"][variant]  # type: ignore[index]
        n_cls = ours_t["correct"] + ours_t["incorrect"]
        p_cls = paper_t["correct"] + paper_t["incorrect"]
        lines.append("")
        lines.append(f"TABLE {number}  Evaluation of the conceptualization algorithm ({title})")
        lines.append(
            f"{'Outcome':<22}{'ours':>8}{'% N(cl)':>9}{'% of ' + str(total):>11}   |"
            f"{'paper':>7}{'% N(cl)':>9}{'% of 991':>10}"
        )
        for name, key in _CONCEPT_ROWS:
            o, p = ours_t[key], paper_t[key]
            in_cls = key in ("correct", "incorrect")
            lines.append(
                f"{name:<22}{o:>8}{_pct(o, n_cls) if in_cls else '      -':>9}{_pct(o, total):>11}   |"
                f"{p:>7}{_pct(p, p_cls) if in_cls else '      -':>9}{_pct(p, 991):>10}"
            )
    return lines


def _table4(report: PlacesReport) -> str:
    lines = ["TABLE IV  Evaluation of place classification (places correct / places)"]
    types = list(next(iter(report.places.values())).keys())
    header = "".join(f"{t.capitalize():>14}" for t in types)
    lines.append(f"{'Model':<30}{header}{'total':>10}   | paper")
    rows = (("distinctiveness", "Distinctiveness only"), ("constrained", "Distinctiveness + constraint"))
    for variant, title in rows:
        row = report.places[variant]
        cells = "".join(f"{f'{row[t][0]}/{row[t][1]}':>14}" for t in types)
        ok = sum(v[0] for v in row.values())
        n = sum(v[1] for v in row.values())
        paper_row = PAPER["places"][variant]  # type: ignore[index]
        paper_cells = ", ".join(f"{t} {v[0]}/{v[1]}" for t, v in paper_row.items())
        paper_total = sum(v[0] for v in paper_row.values())
        lines.append(f"{title:<30}{cells}{f'{ok}/{n}':>10}   | {paper_cells}, total {paper_total}/19")
    return "\n".join(lines) + "\n"
