"""parakin.viz."""
