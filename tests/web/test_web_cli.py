"""Subprocess tests of ``evaluate tabletop`` and ``query`` (semantic_map.cli.tabletop)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from semantic_map.tabletop_data import default_dataset_dir

# Runs the real entry point with this command module registered (whether or not the lead has added it yet).
SHIM = (
    "import sys; import semantic_map.cli as c; "
    "c.COMMAND_MODULES = tuple(dict.fromkeys(c.COMMAND_MODULES + ('semantic_map.cli.tabletop',))); "
    "sys.exit(c.main(sys.argv[1:]))"
)
DATA = default_dataset_dir()
needs_data = pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated yet")


def run(*args: str, cwd: Path | None = None, timeout_s: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", SHIM, *args], capture_output=True, text=True, timeout=timeout_s, cwd=cwd, check=False
    )


def test_bad_query_text_fails_with_a_message(tmp_path: Path) -> None:
    scene = tmp_path / "scene.json"
    scene.write_text("{}")
    r = run("query", "Dog that is on the box?", "--scene", str(scene))
    assert r.returncode == 2
    assert "error:" in r.stderr and "'dog' is not a noun" in r.stderr
    assert "Traceback" not in r.stderr


def test_bad_scene_file_fails_with_a_message(tmp_path: Path) -> None:
    scene = tmp_path / "scene.json"
    scene.write_text('{"objects": [{"id": 1}], "pairs": []}')
    r = run("query", "Cup that is on another object?", "--scene", str(scene), "--data", str(DATA))
    assert r.returncode == 2 and "error:" in r.stderr and "entity" in r.stderr
    r = run("query", "Cup that is on another object?", "--scene", str(tmp_path / "missing.json"))
    assert r.returncode == 2 and "missing.json" in r.stderr


def test_missing_dataset_is_explained(tmp_path: Path) -> None:
    r = run("evaluate", "tabletop", "--data", str(tmp_path))
    assert r.returncode == 2 and "no tabletop dataset" in r.stderr and "simulate tabletop" in r.stderr


@needs_data
def test_evaluate_writes_the_json_contract(tmp_path: Path) -> None:
    out = tmp_path / "eval.json"
    r = run("evaluate", "tabletop", "--scenes", "2", "--json", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    assert "95.2%" in r.stdout and "prototypes" in r.stdout
    doc = json.loads(out.read_text())
    assert doc["scenes"] == 2
    for key in ("noun_rate", "relation_rate", "query_accuracy"):
        assert 0.0 <= doc[key] <= 1.0 and 0.0 <= doc["prototypes_only"][key] <= 1.0
    cliques = doc["web"]["cliques"]  # the default model trains on datasets/tabletop_large
    kinds = {"noun_adjective", "noun_verb", "adjective_verb", "noun_relation", "relation_relation"}
    assert set(cliques) == kinds and all(cliques[k] > 0 for k in kinds), cliques
    assert "web cliques: noun-adjective" in r.stdout


@needs_data
def test_query_on_a_dataset_scene_with_png(tmp_path: Path) -> None:
    scenes = json.loads((DATA / "scenes.json").read_text())
    one = tmp_path / "one.json"
    one.write_text(json.dumps(scenes[0]))
    png = tmp_path / "web.png"
    r = run("query", "Object(s) on the right of the box?", "--scene", str(one), "--png", str(png))
    assert r.returncode == 0, r.stderr
    assert "answer:" in r.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    many = run("query", "Cup that is on another object?", "--scene", str(DATA / "scenes.json"))
    assert many.returncode == 2 and "--scene-id" in many.stderr
    pick = run(
        "query", "Cup that is on another object?", "--scene", str(DATA / "scenes.json"), "--scene-id", scenes[1]["id"]
    )
    assert pick.returncode == 0, pick.stderr


@needs_data
def test_evaluate_fresh_scenes_names_the_regime(tmp_path: Path) -> None:
    out = tmp_path / "fresh.json"
    r = run("evaluate", "tabletop", "--seed", "150", "--scenes", "1", "--json", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    assert "fresh realistic scenes from seed 150" in r.stdout
    doc = json.loads(out.read_text())
    assert doc["scenes"] == 1 and doc["source"]["regime"] == "realistic"
    bad = run("evaluate", "tabletop", "--seed", "150", "--regime", "messy")
    assert bad.returncode == 2 and "realistic" in bad.stderr and "clean" in bad.stderr


def test_a_sentence_outside_the_grammar_gets_one_line_and_exit_2(tmp_path: Path) -> None:
    scene = tmp_path / "scene.json"
    scene.write_text("{}")
    r = run("query", "Is the ball purple?", "--scene", str(scene))
    assert r.returncode == 2 and r.stdout == ""
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: cannot read 'Is the ball purple?': 'purple' is not")
    assert "supported: 'Is the ball on the box?'" in lines[0] and "Which objects can be knocked down?" in lines[0]


@pytest.mark.parametrize(
    ("content", "match"),
    [("{not json", "not valid JSON"), ('{"objects": [], "pairs": []}', "at least one object"), ("[]", "non-empty")],
)
def test_a_bad_scene_file_gets_one_line_and_exit_2(tmp_path: Path, content: str, match: str) -> None:
    scene = tmp_path / "scene.json"
    scene.write_text(content)
    r = run("query", "Is the ball on the box?", "--scene", str(scene), "--data", str(DATA))
    lines = r.stderr.splitlines()
    assert r.returncode == 2 and len(lines) == 1 and lines[0].startswith("error: ") and match in lines[0]


@needs_data
def test_query_json_holds_the_parse_and_the_answer_the_api_gives(tmp_path: Path) -> None:
    from semantic_map import answer_question, parse_question
    from semantic_map.tabletop_data import load_tabletop_dataset
    from semantic_map.web import TabletopWebModel, evidence_from_json

    scenes = json.loads((DATA / "scenes.json").read_text())
    one = tmp_path / "one.json"
    one.write_text(json.dumps(scenes[0]))
    model = TabletopWebModel.from_dataset(load_tabletop_dataset(DATA))
    interp = model.interpret(evidence_from_json(scenes[0]))
    for text, kind in (
        ("Is the ball on the box?", "yes_no"),
        ("Which objects next to the box can be knocked down?", "objects"),
    ):
        out = tmp_path / "answer.json"
        r = run("query", text, "--scene", str(one), "--data", str(DATA), "--json", str(out))  # trains on DATA too
        assert r.returncode == 0, r.stderr
        doc = json.loads(out.read_text())
        expected = answer_question(interp, parse_question(text), model)
        assert doc["query"] == parse_question(text).to_json_dict()
        assert doc["answer"]["kind"] == kind
        assert doc["answer"] == json.loads(json.dumps(expected.to_json_dict()))
        if kind == "yes_no":
            assert isinstance(doc["answer"]["value"], bool) and 0.0 <= doc["answer"]["belief"] <= 1.0
            assert f"answer: {'yes' if doc['answer']['value'] else 'no'} (belief" in r.stdout
        else:
            assert set(doc["answer"]["value"]) <= {o["id"] for o in scenes[0]["objects"]}


@needs_data
def test_a_scene_of_one_object_is_answered(tmp_path: Path) -> None:
    scene = json.loads((DATA / "scenes.json").read_text())[0]
    first = scene["objects"][0]
    one = tmp_path / "one.json"
    one.write_text(json.dumps({"id": "one", "objects": [first], "pairs": []}))
    out = tmp_path / "answer.json"
    r = run("query", "How many objects are on the table?", "--scene", str(one), "--data", str(DATA), "--json", str(out))
    assert r.returncode == 0, r.stderr
    doc = json.loads(out.read_text())
    answer = doc["answer"]
    assert answer["kind"] == "count" and answer["value"] == 1 and answer["objects"] == [first["id"]]
    r = run("query", "What is on the box?", "--scene", str(one), "--data", str(DATA))
    assert r.returncode == 0 and "answer: No such object" in r.stdout
