"""The library's layout: the command line (``zmpwalk.diagrams.cli``) sits on
top of the library, which never imports it, and each module of
``systems/``, ``diagrams/`` and ``models/`` stays short enough to read.

The files are read from the repository (paths relative to its root, found
from this file) and parsed with ``ast``: only import statements count, at
any nesting level; a string naming the CLI (``benchmarks/bench_walks.py``
runs it as a subprocess) is not an import."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CLI = "zmpwalk.diagrams.cli"
# The folders installed as zmpwalk.<folder> (pyproject.toml's package-dir).
LIBRARY = ("diagrams", "systems", "models", "benchmarks")
SHORT = ("systems", "diagrams", "models")
MAX_LINES = 400


def _module_name(path: Path) -> str:
    """The dotted name ``path`` (relative to ROOT) is imported as."""
    parts = ["zmpwalk", *path.with_suffix("").parts]
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imported_modules(source: str, module: str, is_package: bool) -> set:
    """Every module name an import statement of ``source`` (the module named
    ``module``) can load, relative imports resolved: for ``from A import
    b``, both A and A.b (b may be a submodule)."""
    package = module if is_package else module.rpartition(".")[0]
    names = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - (node.level - 1)])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)
    return names


def _imports_cli(names) -> list:
    return sorted(n for n in names if n == CLI or n.startswith(CLI + "."))


def _library_files():
    files = [ROOT / "__init__.py"]
    for folder in LIBRARY:
        files += sorted((ROOT / folder).rglob("*.py"))
    return [f.relative_to(ROOT) for f in files]


def test_the_import_scan_resolves_relative_imports():
    """The scan sees absolute, relative and nested imports of the CLI, and
    not a string naming it."""
    source = (
        "import os\n"
        "def f():\n"
        "    from ..cli import main\n"
        "    from .. import cli\n"
        "s = 'import zmpwalk.diagrams.cli.main'\n"
    )
    found = _imports_cli(_imported_modules(source, "zmpwalk.diagrams.jobs.x", False))
    assert found == [CLI, f"{CLI}.main"]
    assert _imports_cli(
        _imported_modules("import zmpwalk.diagrams.cli.main", "zmpwalk", True)
    ) == [f"{CLI}.main"]
    assert (
        _imports_cli(_imported_modules(source.splitlines()[-1], "zmpwalk", True)) == []
    )
    assert (
        _imports_cli(
            _imported_modules("from . import client", "zmpwalk.diagrams", True)
        )
        == []
    )


def test_no_library_module_imports_the_command_line():
    """No module outside diagrams/cli/ (nor the package's __init__.py)
    imports zmpwalk.diagrams.cli or a module of it."""
    files = _library_files()
    assert Path("diagrams/humanoid_walk.py") in files
    assert Path("benchmarks/bench_walks.py") in files
    offenders = {}
    for path in files:
        if path.parts[:2] == ("diagrams", "cli"):
            continue
        names = _imported_modules(
            (ROOT / path).read_text(), _module_name(path), path.name == "__init__.py"
        )
        if found := _imports_cli(names):
            offenders[str(path)] = found
    assert offenders == {}


@pytest.mark.parametrize("folder", SHORT)
def test_modules_are_at_most_400_lines(folder):
    """Every module of systems/, diagrams/ and models/ has at most 400 lines."""
    files = sorted((ROOT / folder).rglob("*.py"))
    assert files
    long = {
        str(f.relative_to(ROOT)): n
        for f in files
        if (n := len(f.read_text().splitlines())) > MAX_LINES
    }
    assert long == {}
