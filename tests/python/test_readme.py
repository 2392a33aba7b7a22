"""The README's Python example runs as written (matplotlib without a display)."""
import os
import re
import subprocess
import sys

from conftest import CH2, ROOT, require


def test_the_readmes_python_example_runs(tmp_path):
    require(CH2)
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"<!-- python-example:begin -->\n```python\n(.*?)```\n<!-- python-example:end -->", readme, re.S)
    assert block, "README.md has no python-example block"
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, "-c", block.group(1)], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert re.search(r"D_JS 0\.\d+ -> 0\.\d+", done.stdout), done.stdout
    assert (tmp_path / "ch2_tf.json").stat().st_size > 0
