"""parakin.planning."""
