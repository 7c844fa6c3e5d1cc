"""A campaign's progress: a plain line per trial in a log, a tqdm bar on a terminal."""

from __future__ import annotations

import io

from scoopcell.app.campaigns.engine import TrialProgress


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_log_gets_one_plain_line_per_trial_and_no_carriage_returns() -> None:
    log = io.StringIO()
    progress = TrialProgress(log)
    for done in range(1, 4):
        progress(done, 3, done - 1, 10.0 * (3 - done))
    progress.close()
    lines = log.getvalue().splitlines()
    assert lines == [
        "trial 1/3 done, 0 successes, 20 s left",
        "trial 2/3 done, 1 successes, 10 s left",
        "trial 3/3 done, 2 successes, 0 s left",
    ]
    assert "\r" not in log.getvalue()


def test_a_terminal_gets_a_bar_that_ends_at_the_total() -> None:
    tty = Terminal()
    progress = TrialProgress(tty)
    for done in range(1, 5):
        progress(done, 4, done, 1.0)
    assert "4/4" in tty.getvalue() and "successes=4" in tty.getvalue()
    assert "\r" in tty.getvalue()  # a bar redraws its line
