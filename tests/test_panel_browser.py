"""The operator panel in a real browser: headless Chromium (Debian's ``chromium`` and
``chromium-driver``, which ``make test`` installs) driving ``scoopcell panel`` against
``scoopcell serve`` and ``scoopcell sim --realtime``, each its own process on loopback. The
state on screen follows the cell, a refused command shows its reason, the estop button stops a
running order and the arm."""

from __future__ import annotations

import shutil
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

from tests.peers.zenoh_helpers import free_port
from tests.supervision import (
    Supervisor,
    peer,
    scoopcell,
    start_sim_and_service,
    stop,
    task_file,
    wait_for_text,
)

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
ORDER = (
    "order:\n  - {item: meatball, count: 1, target: plate}\n  - {item: meatball, count: 1, target: bowl}\n"
)


def chromium(download_dir: Path) -> webdriver.Chrome:
    """Headless Chromium, with the flags this closed network needs (no background fetches)."""
    if not (shutil.which(CHROMIUM) and shutil.which(CHROMEDRIVER)):
        pytest.fail(
            "headless Chromium is missing: `make test` installs it (apt-get install chromium chromium-driver)"
        )
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1400,1000",
        f"--user-data-dir={download_dir}",
    ):
        opts.add_argument(flag)
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)


@pytest.fixture
def panel_cell(tmp_path: Path) -> Iterator[tuple[str, Supervisor, str]]:
    """sim --realtime, serve and panel as processes; the panel's URL and a supervisor of the cell."""
    task = task_file(
        tmp_path,
        {"bin_table": {"item": "meatball", "count": 3}},
        [{"item": "meatball", "count": 1, "target": "plate"}],
    )
    p_sim, p_srv, p_web = free_port(), free_port(), free_port()
    procs: list[subprocess.Popen[bytes]] = []
    sessions = []
    try:
        procs += start_sim_and_service(tmp_path, task, p_sim, p_srv, ("--realtime",), ("--record",))
        procs.append(
            scoopcell(
                "panel",
                "--connect",
                f"tcp/127.0.0.1:{p_srv}",
                "--listen",
                f"127.0.0.1:{p_web}",
                log=tmp_path / "panel.log",
            )
        )
        wait_for_text(tmp_path / "panel.log", "scoopcell panel: cell 'cell1' at")
        sessions = [peer(None, [p_srv]), peer(None, [p_sim])]
        sup = Supervisor(sessions[0], "cell1", sessions[1])
        sup.wait_for(lambda s: all(d["present"] for d in s["devices"].values()), 30.0, "every device")
        yield f"http://127.0.0.1:{p_web}/", sup, f"tcp/127.0.0.1:{p_srv}"
        sup.close()
    finally:
        for s in sessions:
            s.close()
        for p in reversed(procs):
            stop(p)


def _text(driver: webdriver.Chrome, element_id: str) -> str:
    return driver.find_element(By.ID, element_id).text


def _wait_text(driver: webdriver.Chrome, element_id: str, pred, timeout_s: float = 30.0) -> str:  # type: ignore[no-untyped-def]
    WebDriverWait(driver, timeout_s, poll_frequency=0.05).until(lambda d: pred(_text(d, element_id)))
    return _text(driver, element_id)


def _arm_q(sup: Supervisor) -> list[float]:
    import json

    replies = list(sup.sim_session.get("scoopcell/cell1/dev/arm/rpc/joint_state", timeout=5.0))  # type: ignore[union-attr]
    assert replies and replies[0].ok is not None
    return json.loads(replies[0].ok.payload.to_bytes())["result"]["q_rad"]


@pytest.mark.integration
def test_the_panel_shows_the_cell_refuses_with_reasons_and_estops(
    panel_cell: tuple[str, Supervisor, str], tmp_path: Path
) -> None:
    url, sup, sup_endpoint = panel_cell
    driver = chromium(tmp_path / "chromium")
    try:
        driver.get(url)
        assert _wait_text(driver, "cell-state", lambda t: t == "idle") == "idle"
        assert _wait_text(driver, "link", lambda t: t == "live")
        assert "arm" in _text(driver, "devices") and "not present" not in _text(driver, "devices")
        assert _text(driver, "stock") == "stock: bin_table 3 meatball"  # what the service believes

        # A command the state refuses: the controller's reason on screen, nothing changes.
        driver.find_element(By.ID, "btn-resume").click()
        reply = _wait_text(driver, "reply", lambda t: t.startswith("refused"))
        assert reply == "refused: cannot resume while idle"
        # A malformed order: refused by the panel before it reaches the cell, with the reason.
        driver.find_element(By.ID, "order-text").send_keys("order: [")
        driver.find_element(By.ID, "btn-start").click()
        assert "not YAML" in _wait_text(driver, "reply", lambda t: "not YAML" in t)
        assert sup.state()["state"] == "idle"

        # Start from the form: the cell's state on screen follows it, the order's lines appear.
        field = driver.find_element(By.ID, "order-text")
        field.clear()
        field.send_keys(ORDER)
        driver.find_element(By.ID, "btn-start").click()
        assert _wait_text(driver, "reply", lambda t: t.startswith("ok: start")).startswith(
            "ok: start (run run-"
        )
        _wait_text(driver, "cell-state", lambda t: t.startswith("running_"))
        assert "0/1 meatball → plate" in _wait_text(driver, "order", lambda t: "meatball → bowl" in t)
        _wait_text(driver, "events", lambda t: "transition" in t)
        _wait_text(driver, "task-state", lambda t: t in ("task: pick", "task: choose", "task: scan"), 60.0)
        assert sup.state()["state"].startswith("running_")

        # The README's supervisor session, at the pace of a person: pause takes effect at the
        # next safe point (never mid-pick), resume goes on.
        driver.find_element(By.ID, "btn-pause").click()
        assert _wait_text(driver, "reply", lambda t: t.startswith("ok: pause"))
        assert _wait_text(driver, "cell-state", lambda t: t == "paused", 90.0) == "paused"
        paused_in = [e for e in sup.events if e.get("kind") == "transition"][-2]["state"]
        assert paused_in.startswith("running_") and paused_in not in ("running_pick", "running_lift")
        driver.find_element(By.ID, "btn-resume").click()
        _wait_text(driver, "cell-state", lambda t: t.startswith("running_") or t == "homing", 30.0)

        # Estop while the order runs: the cell is estopped on screen and the arm stands still;
        # ctl watch, following the cell, sees it and ends.
        watch = scoopcell(
            "ctl", "watch", "--until", "estopped", "--connect", sup_endpoint, log=tmp_path / "watch.log"
        )
        try:
            wait_for_text(tmp_path / "watch.log", "cell cell1: running_", 30.0)  # it follows the cell
            driver.find_element(By.ID, "estop").click()
            assert _wait_text(driver, "cell-state", lambda t: t == "estopped", 10.0) == "estopped"
            assert sup.state()["state"] == "estopped"
            time.sleep(0.3)
            q0 = _arm_q(sup)
            time.sleep(0.5)
            assert max(abs(a - b) for a, b in zip(q0, _arm_q(sup), strict=True)) < 1e-3
            driver.save_screenshot(str(tmp_path / "panel.png"))
            assert watch.wait(20) == 0
            watched = (tmp_path / "watch.log").read_text()
            assert "cell cell1: estopped" in watched and 'transition state="estopped"' in watched
        finally:
            stop(watch)  # a failed assertion above must not leave it running into the next test

        driver.find_element(By.ID, "btn-reset").click()
        assert _wait_text(driver, "cell-state", lambda t: t == "idle", 30.0) == "idle"
    finally:
        driver.quit()
    # serve --record: the estopped order was recorded from the device nodes' streams.
    from tests.test_recording import entities

    (run_dir,) = [d for d in (tmp_path / "runs").iterdir() if d.is_dir()]  # beside the service's stock file
    assert {"/arm/q", "/gripper", "/ft", "/camera/image", "/events", "/cell/state"} <= entities(
        run_dir / "recording.rrd"
    )
