"""The primitives system's shared fixture: synthetic demonstrations of three training objects
by three users on the simulated bench, and the models fitted on them (no CNN)."""

from __future__ import annotations

from pathlib import Path

import pytest

from scoopcell.app.cli.main import main
from tests.conftest import ROOT


@pytest.fixture(scope="session")
def fitted(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Demonstrations of three training objects by three users, and the models fitted on them."""
    tmp = tmp_path_factory.mktemp("primitives")
    demos = tmp / "demos.yaml"
    demos.write_text(
        "kind: primitives\n"
        f"cell: {ROOT / 'config/cells/ssg_ur5_primitives.yaml'}\n"
        f"objects_file: {ROOT / 'config/objects/primitives_train.yaml'}\n"
        "objects: [apple, cube, peach]\nusers: 3\nattempts_per_user_and_object: 3\n"
        "directions_deg: [0, -90]\nfps: 20\nseed: 5\n"
    )
    assert main(["demos", "generate", str(demos), "--out", str(tmp / "ds"), "--workers", "2", "--json"]) == 0
    assert (
        main(["primitives", "fit", str(tmp / "ds"), "--out", str(tmp / "models"), "--epochs", "0", "--json"])
        == 0
    )
    return tmp
