"""The Python examples run as a user runs them: the mplib-style script passes its checks; the
Ray example without Ray says so and exits 2, and with Ray (opt-in: TETHERPLAN_TEST_RAY=1, Ray
installed) plans on two local workers as in one process."""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples" / "python"
HAS_RAY = importlib.util.find_spec("ray") is not None


def run(script: str, *args: str, timeout: float = 900) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args], capture_output=True, text=True, timeout=timeout
    )


def test_mplib_style_script_passes_its_checks():
    result = run("mplib_style.py")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "all checks passed" in result.stdout
    assert "FAIL" not in result.stdout


@pytest.mark.skipif(HAS_RAY, reason="Ray is installed here")
def test_ray_example_without_ray_says_so_and_exits_2():
    result = run("ray_batch.py", "--tasks", "1")
    assert result.returncode == 2, result.stdout + result.stderr
    assert "needs Ray" in result.stderr and "pip install ray" in result.stderr
    assert "Traceback" not in result.stderr


RAY_OPT_IN = pytest.mark.skipif(
    os.environ.get("TETHERPLAN_TEST_RAY") != "1", reason="opt-in: TETHERPLAN_TEST_RAY=1 with Ray installed"
)


@RAY_OPT_IN
@pytest.mark.parametrize("source", [[], ["--built"]], ids=["scene_file", "builder"])
def test_ray_example_on_two_local_workers(source):
    assert HAS_RAY, "TETHERPLAN_TEST_RAY=1 needs Ray installed (pip install ray)"
    result = run("ray_batch.py", "--workers", "2", "--tasks", "4", *source)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "workers: 2, tasks: 4" in result.stdout
    assert "identical to the serial run: yes" in result.stdout
