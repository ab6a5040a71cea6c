"""The calibration as text, for a terminal or a plain text pane: each section's summary
(`core.pipeline.summary`) as lines, figures with their one-sigma and units."""

from __future__ import annotations

from core.pipeline.summary import Summary, Table


def summary_lines(summary: Summary, words=str) -> list[str]:
    """The title (with the section's state when it asks for attention), a line a figure
    (its comparison with the truth in brackets), the notes, and the short tables.
    `words`: how a sentence of core's reads (a front end's translation; English as it
    is by default)."""
    state = summary.state_note
    lines = [f"{words(summary.title)}" + (f" [{words(state)}]" if state else "") + ":"]
    for figure in summary.figures:
        lines.append(f"  {words(figure.label)}: {figure.text}"
                     + (f" ({words(figure.truth)})" if figure.truth else ""))
    lines += [f"  {words(note)}" for note in summary.notes]
    for table in summary.tables:
        if not table.detail:
            lines += table_lines(table, words)
    return lines


def table_lines(table: Table, words=str) -> list[str]:
    """A table as aligned columns under its caption."""
    columns = tuple(words(column) for column in table.columns)
    widths = [max(len(row[k]) for row in (columns, *table.rows))
              for k in range(len(columns))]
    out = [f"  {words(table.caption)}:"]
    for row in (columns, *table.rows):
        out.append("    " + "  ".join(cell.ljust(width) for cell, width in zip(row, widths,
                                                                              strict=True)
                                     ).rstrip())
    return out
