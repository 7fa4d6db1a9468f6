"""The example in python/examples/ runs and checks its own plan."""

import subprocess
import sys

from conftest import REPO


def test_the_movingai_example_solves_and_validates(tmp_path):
    out = subprocess.run(
        [sys.executable, str(REPO / "python" / "examples" / "movingai.py")],
        capture_output=True, text=True, cwd=tmp_path, timeout=120,
    )
    assert out.returncode == 0, out.stderr
    assert 'status="solved"' in out.stdout and "lower bound" in out.stdout
    wrote = "wrote movingai.png" in out.stdout
    assert wrote == (tmp_path / "movingai.png").exists()
    assert wrote or "matplotlib is not installed" in out.stdout
