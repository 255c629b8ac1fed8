"""semantic_map."""
