"""Generic analyses: singularity measures, workspace sweeps, rigidity, controllability.

Importing the package registers the families' own workspace sweeps
(:func:`parakin.analysis.workspace.register_workspace`).
"""

from parakin.analysis import orientation_workspace  # noqa: E402,F401  (registers the ns2ups sweep)

from parakin.analysis.workspace import register_workspace  # noqa: E402


def _redundant_planar_workspace(robot, request):  # imported on use: parakin.robots imports parakin.analysis
    from parakin.robots.redundant import planar_workspace

    return planar_workspace(robot, request)


for _arch in ("redundant-planar-ternary", "redundant-planar-binary"):
    register_workspace(_arch, _redundant_planar_workspace)
