"""bipedsim.run(..., report=True): the report `bipedsim run` makes after simulating (figures,
animation, snapshots, report.html), from the same library code; a missing program is the CLI's
message."""
import os
import pathlib
import subprocess

import matplotlib.image
import numpy as np
import pytest

import bipedsim
from conftest import PAPER_STAND, cli

SHORT = {"duration_s": 0.3}


@pytest.fixture(scope="module")
def reported(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "stand"
    return out, bipedsim.run(PAPER_STAND, set=SHORT, out=out, report=True)


def test_report_writes_the_page_figures_and_animation(reported):
    out, r = reported
    assert r.report["html"] == str(out / "report.html")
    html = (out / "report.html").read_text()
    assert "<html" in html and "figures/" in html
    for key in ("mp4", "gif", "snapshots"):
        assert pathlib.Path(r.report[key]).stat().st_size > 1000, key
    assert (out / "model.yaml").exists()  # as the CLI keeps it: `bipedsim report DIR` works
    assert len(r.report["figures"]) >= 4
    for png in r.report["figures"]:
        assert pathlib.Path(png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
        assert pathlib.Path(png).name in html


def test_a_figure_is_drawn_not_blank(reported):
    # A plot has axes, labels and curves: many colours and a good part of the picture not white
    # (a blank or one-colour PNG fails both).
    _, r = reported
    image = matplotlib.image.imread(r.report["figures"][0])[..., :3]
    colours = np.unique((image.reshape(-1, 3) * 255).astype(np.uint8), axis=0)
    assert len(colours) > 20
    assert 0.005 < np.mean(np.any(image < 0.9, axis=-1)) < 0.9


def test_the_same_files_as_the_cli(reported, tmp_path):
    out, _ = reported
    cli_out = tmp_path / "cli"
    cli("run", PAPER_STAND, "--set", "duration_s=0.3", "--quiet", "--out", cli_out)
    names = lambda d: sorted(str(p.relative_to(d)) for p in d.rglob("*") if p.is_file())
    assert names(out) == names(cli_out)


def test_report_needs_out():
    with pytest.raises(ValueError, match="report=True .* give out=DIR"):
        bipedsim.run(PAPER_STAND, set={"duration_s": 0.01}, report=True)


def test_a_missing_program_is_the_clis_message(tmp_path, monkeypatch):
    exe = os.environ.get("BIPEDSIM_EXECUTABLE")
    if not exe:
        pytest.skip("BIPEDSIM_EXECUTABLE is not set (ctest sets it)")
    quick = {"duration_s": 0.01}
    done = subprocess.run([exe, "run", str(PAPER_STAND), "--set", "duration_s=0.01", "--quiet",
                           "--out", str(tmp_path / "cli")], capture_output=True, text=True,
                          env={**os.environ, "PATH": str(tmp_path / "empty")}, check=False)
    assert done.returncode == 4, done.stdout + done.stderr
    said = done.stderr.strip().removeprefix("error: ")
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    with pytest.raises(bipedsim.MissingToolError) as e:
        bipedsim.run(PAPER_STAND, set=quick, out=tmp_path / "py", report=True)
    assert str(e.value) == said.replace(str(tmp_path / "cli"), str(tmp_path / "py")).replace(
        "--no-report", "report=False")
    assert "'gnuplot' was not found on PATH" in str(e.value)
    assert "apt-get install gnuplot-nox" in str(e.value)
    assert (tmp_path / "py" / "log.csv").exists() and (tmp_path / "py" / "summary.json").exists()
