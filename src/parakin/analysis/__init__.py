"""Generic analyses: singularity measures, workspace sweeps, rigidity, controllability.

Importing the package registers the families' own workspace sweeps
(:func:`parakin.analysis.workspace.register_workspace`).
"""

from parakin.analysis import orientation_workspace  # noqa: E402,F401  (registers the ns2ups sweep)
