"""Markdown tables, as the notebooks display them."""

from collections.abc import Iterable, Sequence


def markdown_table(
    header: Sequence[str], rows: Iterable[Sequence], align: str | None = None
) -> str:
    """A GitHub markdown table, one line per row.

    Args:
        header: the column titles.
        rows: the cells of each row, formatted with ``str``.
        align: one letter per column, ``l`` (left) or ``r`` (right); all
            left if None.
    """
    align = align or "l" * len(header)
    if len(align) != len(header) or set(align) - {"l", "r"}:
        raise ValueError(f"align needs one of 'l', 'r' per column, got '{align}'")
    rule = "".join("---|" if a == "l" else "---:|" for a in align)
    lines = ["| " + " | ".join(header) + " |", "|" + rule]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)
