"""Matplotlib figures: top-down maps (Fig. 3/4 of seed 001), scene webs. Imported only where figures are drawn."""
