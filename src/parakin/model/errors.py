"""Errors raised when a robot file, a pose or a joint vector is not valid input."""

from __future__ import annotations


class InputError(ValueError):
    """Bad user input: a file, a field or a value that cannot be used.

    The CLI turns it into a message on stderr and exit code 2.
    """


class RobotFileError(InputError):
    """A robot file that does not load or validate.

    Parameters
    ----------
    source
        The file path or catalog name.
    problems
        ``(field path, message, bad value)`` triples, one per problem; a bad value
        of ``...`` (Ellipsis) means there is none to show (a missing field).
    """

    def __init__(self, source: str, problems: list[tuple[str, str, object]]):
        self.source = source
        self.problems = problems
        lines = [f"{source}: invalid robot file"]
        for field, message, value in problems:
            where = field or "<top level>"
            if value is ...:
                lines.append(f"  {where}: {message}")
                continue
            shown = repr(value)
            if len(shown) > 80:
                shown = shown[:77] + "..."
            lines.append(f"  {where}: {message} (got {shown})")
        super().__init__("\n".join(lines))
