"""``scoopcell render``: a picture of each kind of cell and of its gripper, from the cell files."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from scoopcell.app.cli.main import main


@pytest.mark.parametrize("config", ["config/tasks/tray_assembly.yaml", "config/cells/ssg_iiwa.yaml"])
def test_render_draws_the_cell_and_a_closer_gripper(tmp_path: Path, config: str) -> None:
    cell, gripper = tmp_path / "cell.png", tmp_path / "gripper.jpg"
    assert main(["render", config, "--out", str(cell), "--size", "200x150"]) == 0
    assert main(["render", config, "--gripper", "--out", str(gripper), "--size", "200x150"]) == 0
    a, b = cv2.imread(str(cell)), cv2.imread(str(gripper))
    assert a.shape == b.shape == (150, 200, 3)
    white = lambda im: float(np.mean(np.all(im > 245, axis=2)))  # noqa: E731 (the background)
    assert 0.05 < white(a) < 0.9  # the cell and the sky around it
    assert float(a.std()) > 20 and float(b.std()) > 20
    assert float(np.abs(a.astype(int) - b.astype(int)).mean()) > 20  # another view, not the same picture


def test_render_refuses_a_bad_size_or_file_type(tmp_path: Path) -> None:
    assert (
        main(["render", "config/cells/dsg_ur5.yaml", "--out", str(tmp_path / "x.png"), "--size", "9x9"]) == 2
    )
    assert main(["render", "config/cells/dsg_ur5.yaml", "--out", str(tmp_path / "x.gif")]) == 2
