"""demos/single_metric.py runs and writes its figure and its table, with each single optimum listed."""

import importlib.util
from pathlib import Path

from PIL import Image

DEMO = Path(__file__).resolve().parents[2] / "demos" / "single_metric.py"


def test_single_metric_demo_writes_a_figure_and_a_table_for_table_and_chair(tmp_path):
    spec = importlib.util.spec_from_file_location("single_metric", DEMO)
    demo = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(demo)
    assert demo.main([str(tmp_path)]) == 0
    with Image.open(tmp_path / "single_metric.png") as image:
        assert image.size[0] > 800 and image.size[1] > 800
    text = (tmp_path / "single_metric.md").read_text()
    assert text.count("| area |") == 2 and text.count("| best compromise |") == 2
    assert "## table" in text and "## chair" in text
