"""``python -m semantic_map`` runs the ``semantic-map`` command."""

from semantic_map.cli import main

raise SystemExit(main())
