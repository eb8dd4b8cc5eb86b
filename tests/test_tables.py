"""Markdown tables: the exact text of a small table, and refused alignments."""

import pytest

from zmpwalk.diagrams.results.tables import markdown_table


def test_table_text():
    """Header, alignment rule and rows, cells through str()."""
    text = markdown_table(
        ["walk", "fell", "steps"], [["a", False, 4], ["b", True, 2]], "lrr"
    )
    assert text == (
        "| walk | fell | steps |\n|---|---:|---:|\n| a | False | 4 |\n| b | True | 2 |"
    )
    assert markdown_table(["x"], []) == "| x |\n|---|"


def test_alignment_must_match_the_columns():
    """One letter l or r per column."""
    with pytest.raises(ValueError, match="one of 'l', 'r' per column"):
        markdown_table(["a", "b"], [], "l")
    with pytest.raises(ValueError, match="per column"):
        markdown_table(["a"], [], "c")
