"""The demonstrations dataset (LeRobot layout) and the teleoperation recorder: a recorded input
file replays into the same dataset row."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from scoopcell.app.cli.main import main
from scoopcell.app.primitives.dataset import STATE_NAMES, Episode, dataset_hash, read_dataset, write_dataset
from scoopcell.app.primitives.teleop import FileKeys


def _episode(rng: np.random.Generator, held: bool, n: int = 30) -> Episode:
    state = rng.normal(size=(n, len(STATE_NAMES)))
    state[:, 3:7] /= np.linalg.norm(state[:, 3:7], axis=1, keepdims=True)
    return Episode(
        object="apple",
        shape_class="sphere",
        source="synthetic",
        user="user0",
        strategy="B",
        held=held,
        timestamps_s=np.arange(n) * 0.04,
        state=state,
        pregrasp_frame=n // 2,
        T_world_object=np.eye(4),
        lwh_m=np.array([0.07, 0.075, 0.076]),
        pregrasp=rng.normal(size=8),
        cloud_world_m=rng.normal(size=(50, 3)).astype(np.float32),
    )


def test_dataset_round_trip_in_the_lerobot_layout(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    eps = [_episode(rng, True), _episode(rng, False, 20)]
    write_dataset(tmp_path, eps, fps=25)
    info = json.loads((tmp_path / "meta" / "info.json").read_text())
    assert info["codebase_version"] == "v2.1" and info["total_episodes"] == 2 and info["total_frames"] == 50
    assert info["features"]["observation.state"]["names"] == STATE_NAMES
    table = pq.read_table(tmp_path / "data" / "chunk-000" / "episode_000001.parquet")
    assert table.column("index").to_pylist()[0] == 30  # global frame index runs on across episodes
    assert set(table.column_names) >= {
        "observation.state",
        "action",
        "timestamp",
        "frame_index",
        "episode_index",
    }
    back = read_dataset(tmp_path)
    assert [e.held for e in back] == [True, False]
    np.testing.assert_allclose(back[0].state, eps[0].state, atol=1e-6)  # float32 frames
    np.testing.assert_allclose(back[0].pregrasp, eps[0].pregrasp, atol=1e-6)
    np.testing.assert_allclose(back[1].cloud_world_m, eps[1].cloud_world_m)
    h = dataset_hash(tmp_path)
    write_dataset(tmp_path, eps[:1], fps=25)
    assert dataset_hash(tmp_path) != h


def test_a_bad_input_file_names_its_line(tmp_path: Path) -> None:
    path = tmp_path / "keys.jsonl"
    path.write_text('{"t_s": 0.0, "key": "w"}\n{"t_s": 0.1, "key": "?"}\n')
    with pytest.raises(ValueError, match="line 2: unknown key"):
        list(FileKeys(path).presses())


def test_a_recorded_teleoperation_replays_into_the_same_row(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An operator's keys (here a scripted session: forward, down, tip the scoop, push in,
    close) give an episode and the input file they were obeyed from; replaying that file gives
    the same row and the same frames."""
    keys = ["w"] * 4 + ["f"] * 40 + ["i"] * 2 + ["f"] * 4 + ["w"] * 6 + ["c"]
    script = tmp_path / "session.jsonl"
    script.write_text("".join(json.dumps({"t_s": 0.1 * i, "key": k}) + "\n" for i, k in enumerate(keys)))
    for out, source in (("first", script), ("replay", tmp_path / "first" / "input.jsonl")):
        main(
            [
                "demos",
                "record",
                "--object",
                "apple",
                "--input",
                str(source),
                "--out",
                str(tmp_path / out),
                "--json",
            ]
        )
    summaries = [json.loads(line) for line in capsys.readouterr().out.splitlines() if line.startswith("{")]
    assert summaries[0]["keys"] == len(keys) and summaries[0]["frames"] > 100
    rows = [(tmp_path / d / "meta" / "episodes.jsonl").read_text() for d in ("first", "replay")]
    assert rows[0] == rows[1]
    meta = json.loads(rows[0])
    assert meta["source"] == "teleop" and meta["strategy"] is None
    assert abs(meta["pregrasp"][5] - np.radians(10.0)) < 0.02  # the two 5° tips of the scoop
    first, replay = (read_dataset(tmp_path / d)[0] for d in ("first", "replay"))
    np.testing.assert_array_equal(first.state, replay.state)


def test_record_and_fit_refuse_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "keys.jsonl"
    bad.write_text('{"t_s": 0.0, "key": "w"}\nnot json\n')
    assert main(["demos", "record", "--object", "apple", "--input", str(bad)]) == 2
    assert "line 2" in capsys.readouterr().err
    assert main(["demos", "record", "--object", "no_such_thing", "--input", str(bad)]) == 2
    assert main(["primitives", "fit", str(tmp_path)]) == 2
    assert "not a demonstrations dataset" in capsys.readouterr().err
