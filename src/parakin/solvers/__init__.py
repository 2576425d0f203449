"""parakin.solvers."""
