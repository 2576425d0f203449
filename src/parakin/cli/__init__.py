"""parakin.cli."""
