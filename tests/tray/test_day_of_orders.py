"""Order after order through the cell service, each judged on its own and checked against the
physics (``sim/items`` before and after): the controller never claims an item it did not place,
an order's success is what it did (not what the tray held before), the service believes what
its scans saw, and a restock told with the order is believed."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from scoopcell.app.services.supervision import describe
from tests.supervision import InProcessCell, in_process_cell, task_file

TARGETS = ("plate", "bowl", "glass")


def _order(cell: InProcessCell, target: str, count: int = 1, **extra: Any) -> tuple[dict, dict, dict]:
    """One order to its summary: (items before, items after, summary.json)."""
    before = {i["name"]: i["where"] for i in cell.sup.sim_items()}
    reply = cell.sup.cmd(
        "start", {"order": [{"item": "meatball", "count": count, "target": target}], **extra}
    )
    assert reply["ok"], reply
    st = cell.sup.wait_for(
        lambda s: (s.get("last_summary") or {}).get("run_id") == reply["run_id"], 120.0, "the summary"
    )
    assert st["state"] in ("done", "idle"), st
    after = {i["name"]: i["where"] for i in cell.sup.sim_items()}
    runs = Path(cell.resolved.task.runs_dir)
    return before, after, json.loads((runs / reply["run_id"] / "summary.json").read_text())


def _newly_in(before: dict, after: dict) -> dict[str, int]:
    out: dict[str, int] = {}
    for name, where in after.items():
        if where in TARGETS and before.get(name) != where:
            out[where] = out.get(where, 0) + 1
    return out


@pytest.mark.integration
def test_ten_orders_in_a_row_claim_only_what_the_physics_finds(tmp_path: Path) -> None:
    """Ten one-item orders into the plate, bowl and glass in turn, from two pans: every claim
    of the controller is backed by an item newly in that order's target, every order's success
    is the physics' verdict on that order alone (the second order into the plate used to read
    "1 meatball too many in plate": the first order's), and the times are filled in."""
    sources = {
        "bin_table": {"item": "meatball", "count": 6},
        "bin_mid_shelf": {"item": "meatball", "count": 6},
    }
    task = task_file(tmp_path, sources, [{"item": "meatball", "count": 1, "target": "plate"}])
    false_claims, placed = 0, 0
    with in_process_cell(task) as cell:
        for k in range(10):
            target = TARGETS[k % 3]
            before, after, summary = _order(cell, target)
            new = _newly_in(before, after)
            claimed = sum(line["controller_placed"] for line in summary["order"])
            false_claims += max(0, claimed - new.get(target, 0))
            right = new == {target: 1}
            placed += right
            assert summary["success"] == right, (k, new, summary["not_done"])
            assert summary["sim_time_s"] > 0 and summary["wall_time_s"] > 0, summary
    assert false_claims == 0
    assert placed >= 8, f"only {placed} of 10 orders placed their meatball"


@pytest.mark.integration
def test_the_service_believes_its_scans_and_a_restock_it_is_told_of(tmp_path: Path) -> None:
    """The pan is emptied behind the service's back down to 2 meatballs: after one order it
    believes the pan holds what its scan saw less what it placed (1), not the file's 5 less 1,
    so an order for 2 is refused; told of a restock with the order, it believes that. The
    belief is kept beside the runs while the service runs."""
    sources = {"bin_table": {"item": "meatball", "count": 5}}
    task = task_file(tmp_path, sources, [{"item": "meatball", "count": 1, "target": "plate"}])
    with in_process_cell(task) as cell:
        r = cell.sup.restock({"bin_table": {"item": "meatball", "count": 2}}, seed=3)
        assert r["ok"] and r["spawned"] == {"bin_table": 2}, r
        _, _, summary = _order(cell, "plate")
        assert summary["success"], summary["not_done"]
        assert cell.sup.state()["stock"] == {"bin_table": {"item": "meatball", "count": 1}}
        assert "  stock: bin_table 1 meatball" in describe(cell.sup.state())  # as ctl status shows it
        refused = cell.sup.cmd("start", {"order": [{"item": "meatball", "count": 2, "target": "bowl"}]})
        assert not refused["ok"] and "hold 1" in refused["error"], refused
        stock = {"bin_table": {"item": "meatball", "count": 4}}
        assert cell.sup.restock(stock, seed=4)["ok"]
        before, after, summary = _order(cell, "bowl", 2, sources=stock)
        assert summary["success"] and _newly_in(before, after) == {"bowl": 2}, summary["not_done"]
        assert cell.sup.state()["stock"]["bin_table"]["count"] == 2
        kept = Path(cell.resolved.task.runs_dir) / "stock-cell1.json"
        assert '"count": 2' in kept.read_text()  # a controller killed now starts from this
    assert not kept.exists()  # a clean stop forgets it: the next shift starts from the task file


@pytest.mark.integration
def test_a_restock_request_that_does_not_fit_is_refused(tmp_path: Path) -> None:
    """``sim/restock`` names what is wrong and leaves the world as it was."""
    task = task_file(
        tmp_path,
        {"bin_table": {"item": "meatball", "count": 2}},
        [{"item": "meatball", "count": 1, "target": "plate"}],
    )
    with in_process_cell(task) as cell:
        n = len(cell.sup.sim_items())
        for body, words in [
            ({"plate": {"item": "meatball", "count": 1}}, "not a source"),
            ({"bin_table": {"item": "unicorn", "count": 1}}, "unknown item"),
            ({"bin_table": {"item": "meatball", "count": 99}}, "sources"),
            ("everything", "expected"),
        ]:
            r = cell.sup.restock(body)  # type: ignore[arg-type]
            assert not r["ok"] and words in r["error"], (body, r)
        assert len(cell.sup.sim_items()) == n
