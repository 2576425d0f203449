"""What every command shares: loading the robot, printing JSON, exit codes.

Exit codes (``docs/cli.md``): 0 success; 1 the computation ran but did not
succeed (the JSON is still printed, with ``"status"``); 2 bad usage or input
(a message on stderr naming the problem, no traceback).
"""

from __future__ import annotations

import functools
import json
import sys
from typing import Any, Callable, NoReturn

import numpy as np
import typer
from rich.console import Console
from rich.markup import escape

from parakin import __version__
from parakin.model.errors import InputError
from parakin.robots import load_robot

stderr = Console(stderr=True)
stdout = Console()

EXIT_OK, EXIT_FAILED, EXIT_INPUT = 0, 1, 2


def fail_input(message: str) -> NoReturn:
    """Report bad input on stderr and exit 2."""
    # The message is text, not markup: "parakin[dask]" or "[x, y]" must print as written.
    stderr.print(f"[bold red]error:[/] {escape(str(message))}", highlight=False, markup=True, soft_wrap=True)
    raise typer.Exit(EXIT_INPUT)


def handles_input_errors(func: Callable[..., Any]) -> Callable[..., Any]:
    """Turn :class:`InputError` raised while running a command into exit code 2."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except InputError as exc:
            fail_input(str(exc))

    return wrapper


def robot_from(source: str) -> Any:
    """The robot of a catalog name or file; errors become exit 2."""
    return load_robot(source)


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, (float, np.floating)):
        f = float(value)
        return f if np.isfinite(f) else None
    return value


def emit(payload: dict[str, Any], robot: str | None, as_json: bool, human: Callable[[dict[str, Any]], None]) -> None:
    """Print the result: one JSON object on stdout (``--json``) or a human rendering."""
    body: dict[str, Any] = {}
    if robot is not None:
        body["robot"] = robot
    body["parakin_version"] = __version__
    body.update(payload)
    body = _plain(body)
    if as_json:
        sys.stdout.write(json.dumps(body, allow_nan=False) + "\n")
    else:
        human(body)


def finish(ok: bool) -> None:
    """Exit 1 when the computation did not succeed."""
    if not ok:
        raise typer.Exit(EXIT_FAILED)


def print_mapping(body: dict[str, Any]) -> None:
    """Default human rendering: the JSON, pretty-printed."""
    stdout.print_json(json.dumps(body))
