"""The MuJoCo tabletop world of the concept web (seed 000)."""
