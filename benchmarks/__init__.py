"""Benchmarks, installed as ``zmpwalk.benchmarks``: ``bench`` (the
``zmpwalk bench`` command: generator throughput, walk speed against the plant
alone, start-up) with its walks in ``bench_walks``; the other modules are
long runs whose tables go into ``docs/``, each run as
``python benchmarks/NAME.py``."""
