"""Every notebook in notebooks/ runs to the end in short mode, with the test's
own Python, is committed with its outputs cleared, and holds no library code."""

import ast
import json
import sys
from pathlib import Path

import nbformat
import pytest
from jupyter_client.kernelspec import KernelSpecManager
from jupyter_client.manager import KernelManager
from nbclient import NotebookClient

NOTEBOOK_DIR = Path(__file__).resolve().parent.parent / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("*.ipynb"))
SHORT_MODE_VARIABLE = "ZMPWALK_NOTEBOOK_SHORT"
CELL_TIMEOUT_S = 300
KERNEL_NAME = "zmpwalk-test"
MAX_DEF_LINES = 10  # a longer function belongs in the library
# Paths and notes that are not shipped with the repository.
OUTSIDE_WORDS = ("shared/", "papers/", "DRAKE_NOTES", "STYLE.md", "/work/")


def kernel_manager(spec_dir: Path) -> KernelManager:
    """A kernel manager whose only kernel runs sys.executable, so the notebooks
    see this venv whatever kernelspecs the machine has installed."""
    kernel_dir = spec_dir / KERNEL_NAME
    kernel_dir.mkdir(parents=True)
    spec = {
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "zmpwalk test kernel",
        "language": "python",
    }
    (kernel_dir / "kernel.json").write_text(json.dumps(spec))
    specs = KernelSpecManager(kernel_dirs=[str(spec_dir)], ensure_native_kernel=False)
    return KernelManager(kernel_name=KERNEL_NAME, kernel_spec_manager=specs)


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_runs_in_short_mode(path, tmp_path, monkeypatch):
    """All cells execute without an error, with the short-mode variable set
    (the kernel inherits the environment) and notebooks/ as working folder;
    the first code cell reads the variable."""
    monkeypatch.setenv(SHORT_MODE_VARIABLE, "1")
    notebook = nbformat.read(path, as_version=4)
    first = next(cell for cell in notebook.cells if cell.cell_type == "code")
    assert SHORT_MODE_VARIABLE in first.source and "running_as_notebook" in first.source
    client = NotebookClient(
        notebook,
        km=kernel_manager(tmp_path / "kernels"),
        timeout=CELL_TIMEOUT_S,
        allow_errors=False,
        resources={"metadata": {"path": str(NOTEBOOK_DIR)}},
    )
    # With allow_errors=False a failing cell raises CellExecutionError, which
    # names the cell and fails the test.
    client.execute()


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_committed_without_outputs(path):
    """Code cells carry no outputs and no execution counts, so diffs show
    only the code."""
    notebook = nbformat.read(path, as_version=4)
    nbformat.validate(notebook)
    dirty = [
        index
        for index, cell in enumerate(notebook.cells)
        if cell.cell_type == "code" and (cell.outputs or cell.execution_count)
    ]
    assert dirty == [], f"{path.name}: clear the outputs of cells {dirty}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_holds_no_library_code(path):
    """The notebooks import the library: no sys.path edits, no function of
    more than MAX_DEF_LINES lines, no path outside the repository."""
    notebook = nbformat.read(path, as_version=4)
    for index, cell in enumerate(notebook.cells):
        for word in OUTSIDE_WORDS:
            assert word not in cell.source, f"{path.name} cell {index}: '{word}'"
        if cell.cell_type != "code":
            continue
        assert "sys.path" not in cell.source, f"{path.name} cell {index}"
        code = "\n".join(
            line for line in cell.source.splitlines() if not line.startswith("%")
        )
        for node in ast.walk(ast.parse(code)):
            if isinstance(node, ast.FunctionDef):
                length = node.end_lineno - node.lineno + 1
                assert length <= MAX_DEF_LINES, (
                    f"{path.name} cell {index}: {node.name} has {length} lines"
                )
