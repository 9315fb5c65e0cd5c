"""Every study of the paper runs end to end on its reduced grid and draws its figure."""

import subprocess
import sys
from pathlib import Path

from PIL import Image

from fgmbs.studies.catalogue import STUDIES

ROOT = Path(__file__).resolve().parents[2]


def test_all_studies_produce_their_figures_and_report(tmp_path):
    out = tmp_path / "studies"
    result = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "studies" / "all"), "--grid", "reduced", "--out", str(out), "--quiet"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    report = (out / "report.md").read_text()
    for name in STUDIES:
        figure = out / name / f"{name}.png"
        width, height = Image.open(figure).size
        assert width > 500 and height > 300, name  # a drawn figure, not an empty file
        assert f"({name}/{name}.png)" in report
    assert "failed" not in report  # every reduced case ran
