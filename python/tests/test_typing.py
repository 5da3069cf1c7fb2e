"""The package's type stubs: they match the extension module (mypy's stubtest), the examples
type-check against them under `mypy --strict`, and every stub item has a docstring. Runs the
mypy that scripts/test-python.sh installs (pinned), on the installed package."""

import ast
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import tetherplan

ROOT = Path(__file__).resolve().parents[2]
STUB = Path(tetherplan.__file__).with_name("_native.pyi")


def run_mypy(*args: str) -> subprocess.CompletedProcess[str]:
    """`python -m ARGS` with a cache of its own, from the repository's root."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, MYPY_CACHE_DIR=cache)
        return subprocess.run(
            [sys.executable, "-m", *args], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600
        )


def test_the_installed_package_carries_its_stubs():
    package = Path(tetherplan.__file__).parent
    assert STUB.is_file()
    assert (package / "py.typed").is_file()


def test_stubs_match_the_extension_module():
    result = run_mypy("mypy.stubtest", "tetherplan", "--concise")
    assert result.returncode == 0, result.stdout + result.stderr


def test_examples_type_check_strictly():
    result = run_mypy("mypy", "--strict", "examples/python")
    assert result.returncode == 0, result.stdout + result.stderr


def test_a_wrong_call_fails_the_type_check(tmp_path):
    """The stubs have concrete types: mypy refuses a wrong argument and a wrong use of a
    result (so the test above could fail)."""
    wrong = tmp_path / "wrong.py"
    wrong.write_text(
        "import tetherplan\n"
        "scene = tetherplan.Scene.load('paper.toml')\n"
        "scene.fk(3, [0.0] * 6)\n"
        "name: int = scene.plan().segments[0].name\n"
    )
    result = run_mypy("mypy", "--strict", str(wrong))
    assert result.returncode == 1
    assert 'Argument 1 to "fk" of "Scene" has incompatible type "int"' in result.stdout
    assert 'Incompatible types in assignment (expression has type "str", variable has type "int")' in result.stdout


def stub_items():
    """(qualified name, node) of every public class, function and method of the stub."""
    tree = ast.parse(STUB.read_text())
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)) and not node.name.startswith("_"):
            yield node.name, node
            if isinstance(node, ast.ClassDef):
                for item in node.body:
                    if isinstance(item, ast.FunctionDef) and not item.name.startswith("_"):
                        yield f"{node.name}.{item.name}", item


def test_every_stub_item_has_a_docstring():
    missing = [name for name, node in stub_items() if not ast.get_docstring(node)]
    assert not missing, f"stub items without a docstring: {missing}"


def test_the_stubs_and_the_runtime_agree_on_the_exported_names():
    tree = ast.parse(STUB.read_text())
    exported = next(
        ast.literal_eval(node.value)
        for node in tree.body
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "__all__" for t in node.targets)
    )
    assert sorted(exported) == sorted(tetherplan.__all__)
