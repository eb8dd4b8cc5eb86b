"""``python -m zmpwalk.diagrams.cli``: the ``zmpwalk`` command."""

from zmpwalk.diagrams.cli.main import run

run()
