"""The stock a tray service keeps beside its runs: read back after a crash, refused when it is
for other sources or unreadable (the task file's then, and the line says why)."""

from __future__ import annotations

from pathlib import Path

from scoopcell.app.tray.stock import load_stock, save_stock, stock_path
from scoopcell.app.tray.task import SourceFill

CONFIGURED = {
    "bin_table": SourceFill(item="meatball", count=6),
    "bin_mid_shelf": SourceFill(item="meatball", count=5),
}


def test_kept_stock_is_read_back(tmp_path: Path) -> None:
    path = stock_path(tmp_path, "cell1")
    save_stock(path, {**CONFIGURED, "bin_table": SourceFill(item="meatball", count=2)})
    got, said = load_stock(path, CONFIGURED)
    assert got["bin_table"].count == 2 and got["bin_mid_shelf"].count == 5
    assert "last seen" in said and "bin_table 2" in said


def test_no_file_other_sources_or_garbage_fall_back_to_the_task_file(tmp_path: Path) -> None:
    path = stock_path(tmp_path, "cell1")
    assert load_stock(path, CONFIGURED) == (CONFIGURED, "stock from the task file")
    save_stock(path, {"bin_table": SourceFill(item="carrot", count=3)})
    got, said = load_stock(path, CONFIGURED)
    assert got == CONFIGURED and "other sources" in said
    path.write_text("{not json")
    got, said = load_stock(path, CONFIGURED)
    assert got == CONFIGURED and "unreadable" in said
