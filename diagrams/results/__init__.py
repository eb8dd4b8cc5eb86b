"""What a run leaves: its logged signals, metrics, figures (drawn in a
second process, ``painter``), the Meshcat replay, the progress line, and the
result folders, written whole or not at all (``folders``)."""
