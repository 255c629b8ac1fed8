"""Regenerate datasets/tabletop (thin wrapper of ``semantic-map simulate tabletop``).

.venv/bin/python tools/make_tabletop_dataset.py --seed 0 --out datasets/tabletop
"""

from __future__ import annotations

import argparse
import logging
import sys

from semantic_map.cli.tabletop_sim import add_arguments, run_simulate_tabletop


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_arguments(parser)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    return run_simulate_tabletop(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
