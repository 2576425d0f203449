"""Robot files: the YAML schema (pydantic), loading with precise errors, the catalog."""

from parakin.model.catalog import names as catalog_names
from parakin.model.errors import InputError, RobotFileError
from parakin.model.loading import load_description, load_robot

__all__ = ["InputError", "RobotFileError", "catalog_names", "load_description", "load_robot"]
