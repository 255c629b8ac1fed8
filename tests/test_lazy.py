"""The package's lazy re-exports: every public name resolves, nothing heavy loads before it is used."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import semantic_map
import semantic_map.concepts
from semantic_map._lazy import exported_names


@pytest.mark.parametrize("package", [semantic_map, semantic_map.concepts])
def test_the_type_checking_block_is_the_public_api(package) -> None:
    names = exported_names(Path(package.__file__))
    assert set(names) | ({"__version__"} if package is semantic_map else set()) == set(package.__all__)
    for name in package.__all__:
        value = getattr(package, name)
        assert value is not None
        if name != "__version__":
            module = sys.modules[f"{package.__name__}{names[name]}" if names[name] != "." else package.__name__]
            assert getattr(module, name) is value  # the very object the defining module holds
    assert set(package.__all__) <= set(dir(package))


def test_an_unknown_name_is_an_attribute_error_and_a_subpackage_is_imported() -> None:
    with pytest.raises(AttributeError, match="has no attribute 'no_such_name'"):
        _ = semantic_map.no_such_name
    assert semantic_map.web.__name__ == "semantic_map.web"


def test_import_and_the_command_line_parser_load_no_scientific_stack() -> None:
    code = (
        "import sys\n"
        "import semantic_map\n"
        "first = sorted({m.split('.')[0] for m in sys.modules} & {'numpy', 'scipy', 'sklearn'})\n"
        "from semantic_map.cli import main\n"
        "try:\n"
        "    main(['train', 'places', '--help'])\n"
        "except SystemExit:\n"
        "    pass\n"
        "print(first, sorted({m.split('.')[0] for m in sys.modules} & {'scipy', 'sklearn'}))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    assert out.stdout.strip().splitlines()[-1] == "[] []", out.stdout
