"""examples/python/paper_walk_ankle_torque.py end to end: the paper's walk run from Python and
its ankle torques drawn to a PNG."""
import os
import pathlib
import subprocess
import sys

import matplotlib.image

SOURCE_DIR = pathlib.Path(os.environ.get("BIPEDSIM_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[3]))
SCRIPT = SOURCE_DIR / "examples" / "python" / "paper_walk_ankle_torque.py"


def test_the_example_walks_and_draws_the_ankle_torques(tmp_path):
    png = tmp_path / "ankle.png"
    done = subprocess.run([sys.executable, str(SCRIPT), str(png)], cwd=tmp_path,
                          capture_output=True, text=True, check=False, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    # The paper's walk as the README measures it: 10 steps, not fallen.
    assert "completed True, fell False" in done.stdout
    assert "walk: 10 steps" in done.stdout
    image = matplotlib.image.imread(png)
    # figsize 10 x 4.5 in at 120 dpi.
    assert image.shape[:2] == (540, 1200)
    # Not a blank canvas: two traces, shading, axes and text give many distinct colours.
    colours = {tuple(p) for p in image.reshape(-1, image.shape[2])[::7].round(3).tolist()}
    assert len(colours) > 50
    assert png.stat().st_size > 20_000
