"""The static report: every catalog robot with interactive 3-D views (``parakin report``, ``make run``).

* :mod:`parakin.report.scene` -- the 3-D scene of a robot: the optional family hook
  ``robot.scene(frames) -> dict`` and the generic fallback from ``describe()`` and
  the inverse kinematics;
* :mod:`parakin.report.figures` -- plotly figures (scene animation, workspace cloud);
* :mod:`parakin.report.pages` -- the HTML templates;
* :mod:`parakin.report.sections` -- the per-family sections (maneuvers, family figures):
  :func:`register_section`, the modules ``parakin.report.sections_<family>``;
* :mod:`parakin.report.site` -- :func:`build_site`, which writes the site.

See ``docs/report.md``.
"""

from parakin.report.scene import generic_scene, robot_scene, validate_scene
from parakin.report.sections import register_section, run_sections, sections_for
from parakin.report.site import ReportOptions, build_site

__all__ = ["ReportOptions", "build_site", "generic_scene", "register_section", "robot_scene", "run_sections",
           "sections_for", "validate_scene"]
