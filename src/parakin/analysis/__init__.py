"""parakin.analysis."""
