"""The calibration as text, for a terminal or a plain text pane: each section's summary
(`core.pipeline.summary`) as lines, figures with their one-sigma and units."""

from __future__ import annotations

from core.pipeline.summary import Summary, Table


def summary_lines(summary: Summary) -> list[str]:
    """The title (with the section's state when it asks for attention), a line a figure
    (its comparison with the truth in brackets), the notes, and the short tables."""
    state = summary.state_note
    lines = [f"{summary.title}" + (f" [{state}]" if state else "") + ":"]
    for figure in summary.figures:
        lines.append(f"  {figure.label}: {figure.text}"
                     + (f" ({figure.truth})" if figure.truth else ""))
    lines += [f"  {note}" for note in summary.notes]
    for table in summary.tables:
        if not table.detail:
            lines += table_lines(table)
    return lines


def table_lines(table: Table) -> list[str]:
    """A table as aligned columns under its caption."""
    widths = [max(len(row[k]) for row in (table.columns, *table.rows))
              for k in range(len(table.columns))]
    out = [f"  {table.caption}:"]
    for row in (table.columns, *table.rows):
        out.append("    " + "  ".join(cell.ljust(width) for cell, width in zip(row, widths,
                                                                              strict=True)
                                     ).rstrip())
    return out
