"""``parakin examples``: the seeds' numeric examples, published vs computed."""

from __future__ import annotations

from typing import Annotated, Any, Optional

import typer

from parakin.cli.common import emit, fail_input, finish, handles_input_errors, stdout
from parakin.cli.main import app
from parakin.examples import examples


@app.command("examples")
@handles_input_errors
def examples_command(
    example_id: Annotated[Optional[str], typer.Option("--id", help="Only this example (see the list without --id).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Compute every registered seed example and compare it with the published value (exit 1 if one disagrees that is not a known discrepancy)."""
    registry = examples()
    if example_id is not None:
        if example_id not in registry:
            fail_input(f"--id: no example {example_id!r}; known: {', '.join(sorted(registry))}")
        selected = [registry[example_id]]
    else:
        selected = [registry[k] for k in sorted(registry)]
    rows = [ex.evaluate() for ex in selected]

    def human(body: dict[str, Any]) -> None:
        from rich.table import Table

        table = Table("id", "section", "quantity", "published", "computed", "agrees", title="seed examples")
        for row in body["examples"]:
            mark = "[green]yes[/]" if row["agrees"] else "[red]no[/]"
            table.add_row(row["id"], row["section"], row["quantity"], str(row["published"]), _short(row["computed"]), mark)
        stdout.print(table)

    agreeing = sum(r["agrees"] for r in rows)
    failing = [r["id"] for r in rows if not r["agrees"] and not r["known_discrepancy"]]
    emit({"examples": rows, "count": len(rows), "agreeing": agreeing, "failing": failing}, None, as_json, human)
    finish(not failing)


def _short(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list):
        return "[" + ", ".join(_short(v) for v in value) + "]"
    return str(value)
