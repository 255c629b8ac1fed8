"""``python -m semantic_map`` runs the ``semantic-map`` command."""

from semantic_map.cli import main

if __name__ == "__main__":
    raise SystemExit(main())
