"""``scoopcell declutter eval``: a policy on the test cases (thesis ch. 5.3.3, Table 5.2),
greedy, each case run ``runs_per_scene`` times in parallel worker processes.

A run ends when the scene is clear (or the heightmap shows it clear: what is left lies beyond
the camera's map), after ``max_failures_in_row`` failed actions in a row, or after
``max_actions_per_object`` × the scene's objects. Per run (Table 5.2's definitions):
completion = objects grasped / objects in the scene; action efficiency = objects grasped /
actions; grasp success = successful grasps / grasp actions. An object counts as grasped when
it lands in the bin (the physics' verdict); the hand's own verdict (finger motor) is reported
beside it with how often the two disagree."""

from __future__ import annotations

import json
import multiprocessing as mp
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
from tqdm import tqdm

from scoopcell.app.config.kinds import find_config
from scoopcell.app.config.objects import load_object_set
from scoopcell.app.declutter.config import EvalConfig, load_cell
from scoopcell.app.declutter.figures import THESIS_TABLE_5_2
from scoopcell.app.declutter.policy import QPolicy, load_model
from scoopcell.app.declutter.scenes import read_test_case
from scoopcell.app.declutter.session import DeclutterSession, StepResult


@dataclass
class RunRecord:
    """One run of one test case: its counts and every step."""

    scene: str
    run: int
    objects: int
    actions: int = 0
    grasps: int = 0
    grasped: int = 0  # objects that reached the bin
    physics_grasps: int = 0  # grasps that held at the lift
    motor_grasps: int = 0  # grasps the hand called held
    disagreements: int = 0
    pushes: int = 0
    steps: list[dict[str, Any]] = field(default_factory=list)

    def metrics(self) -> dict[str, float]:
        """Completion, action efficiency and grasp success of the run (fractions)."""
        return {
            "completion": self.grasped / max(self.objects, 1),
            "action_efficiency": self.grasped / max(self.actions, 1),
            "grasp_success": self.physics_grasps / max(self.grasps, 1),
            "motor_grasp_success": self.motor_grasps / max(self.grasps, 1),
        }


_SESSION: dict[str, Any] = {}


def _init_worker(cell_path: str, objects_path: str, policy_path: str, seed: int) -> None:
    torch.set_num_threads(1)
    net, _ = load_model(Path(policy_path))
    objects = load_object_set(Path(objects_path))
    session = DeclutterSession(load_cell(Path(cell_path)), objects, seed=seed)
    _SESSION["session"], _SESSION["policy"] = session, QPolicy(net, session.reach)


def _record(rec: RunRecord, r: StepResult) -> None:
    rec.actions += 1
    if r.action.primitive == "grasp":
        rec.grasps += 1
        rec.physics_grasps += int(r.physics_success)
        rec.motor_grasps += int(r.motor_success)
        rec.disagreements += int(r.physics_success != r.motor_success)
    else:
        rec.pushes += 1
    rec.grasped += int(r.grasped is not None)
    rec.steps.append(
        {
            "action": asdict(r.action),
            "reward": r.reward,
            "motor": r.motor_success,
            "physics": r.physics_success,
            "grasped": r.grasped,
            "reason": r.reason,
            "details": {k: round(v, 4) for k, v in r.details.items()},
        }
    )


def run_seed(seed: int, case_index: int, run: int) -> int:
    """The seed of run ``run`` of the ``case_index``-th test case: each run its own noise,
    the same whichever worker runs it, after whatever."""
    return int(np.random.SeedSequence([seed, case_index, run]).generate_state(1)[0])


def run_case(case: str, run: int, max_failures: int, max_actions_per_object: int, seed: int = 0) -> RunRecord:
    """One run of a test case in this worker's session (greedy policy), its noise from ``seed``."""
    session: DeclutterSession = _SESSION["session"]
    policy: QPolicy = _SESSION["policy"]
    session.reseed(seed)
    policy.futile.forget()
    session.place_scene(read_test_case(Path(case)))
    rec = RunRecord(Path(case).stem, run, session.objects_left)
    hm = session.observe()
    failures = 0
    while (
        session.objects_left
        and not hm.looks_clear()  # what is left lies beyond the camera's map (VPG's end too)
        and failures < max_failures
        and rec.actions < max_actions_per_object * rec.objects
    ):
        before = hm
        result, hm = session.execute(policy.choose(before).action, before)
        if not result.motor_success:  # futile if the scene is also unchanged (the policy checks)
            policy.note_futile(result.action, before)
        _record(rec, result)
        failures = (
            0 if (result.grasped or (result.action.primitive == "push" and result.changed)) else failures + 1
        )
    return rec


def _job(args: tuple[str, int, int, int, int]) -> RunRecord:
    return run_case(*args)


def summarise(records: list[RunRecord]) -> dict[str, Any]:
    """Per scene and overall means of the runs' metrics, and the verdicts' disagreement."""
    scenes = []
    for name in sorted({r.scene for r in records}):
        rs = [r for r in records if r.scene == name]
        m = {k: float(np.mean([r.metrics()[k] for r in rs])) for k in rs[0].metrics()}
        scenes.append({"scene": name, "runs": len(rs), **m})
    all_m = {k: float(np.mean([r.metrics()[k] for r in records])) for k in records[0].metrics()}
    grasps = sum(r.grasps for r in records)
    return {
        "scenes": scenes,
        "all": {"runs": len(records), **all_m},
        "verdicts": {
            "grasps": grasps,
            "disagreements": sum(r.disagreements for r in records),
            "motor_said_held": sum(r.motor_grasps for r in records),
            "physics_held": sum(r.physics_grasps for r in records),
        },
        "actions": sum(r.actions for r in records),
    }


def evaluate(cfg: EvalConfig, policy_path: Path, out: Path, progress: bool = True) -> dict[str, Any]:
    """Run every test case ``runs_per_scene`` times; write ``results.json``, ``runs.jsonl`` and
    ``results.md`` to ``out`` and return the summary."""
    _, train_cfg = load_model(policy_path)
    cell = cfg.cell or find_config(Path(train_cfg["cell"]))
    jobs = [
        (str(c), k, cfg.max_failures_in_row, cfg.max_actions_per_object, run_seed(cfg.seed, i, k))
        for i, c in enumerate(cfg.test_cases)
        for k in range(cfg.runs_per_scene)
    ]
    for c in cfg.test_cases:
        read_test_case(c, set(load_object_set(cfg.objects)))  # a bad file fails before any worker starts
    out.mkdir(parents=True, exist_ok=True)
    records: list[RunRecord] = []
    ctx = mp.get_context("spawn")
    with (
        ctx.Pool(
            cfg.workers,
            initializer=_init_worker,
            initargs=(str(cell), str(cfg.objects), str(policy_path), cfg.seed),
        ) as pool,
        (out / "runs.jsonl").open("w") as log,
    ):
        for rec in tqdm(
            pool.imap_unordered(_job, jobs), total=len(jobs), desc="declutter eval", disable=not progress
        ):
            records.append(rec)
            log.write(json.dumps({**asdict(rec), "metrics": rec.metrics()}) + "\n")
            log.flush()
    summary = {"policy": str(policy_path), "primitives": train_cfg["primitives"], **summarise(records)}
    (out / "results.json").write_text(json.dumps(summary, indent=1))
    (out / "results.md").write_text(results_markdown(summary))
    return summary


def results_markdown(summary: dict[str, Any]) -> str:
    """Table 5.2's layout (percent) with the thesis's row of the same strategy beside ours."""
    kind = "push_grasp" if "push" in summary["primitives"] else "grasp_only"
    thesis = THESIS_TABLE_5_2[kind]
    lines = [
        f"# Decluttering test ({kind.replace('_', '-')}), policy `{summary['policy']}`",
        "",
        "Percent; ours beside thesis Table 5.2, the Soft ScoopGripper's row of the same strategy (the thesis tested no "
        "parallel jaw; its scene k is our k-th test case, in file-name order).",
        "",
        "| test scene | runs | completion | action efficiency | grasp success | thesis completion | thesis action eff. | thesis grasp success |",
        "|---|---|---|---|---|---|---|---|",
    ]
    rows = [*summary["scenes"], {"scene": "all", **summary["all"]}]
    for k, s in enumerate(rows, start=1):
        key = "all" if s["scene"] == "all" else str(k)
        t = thesis.get(key, (float("nan"),) * 3)
        lines.append(
            f"| {s['scene']} | {s['runs']} | {100 * s['completion']:.1f} | {100 * s['action_efficiency']:.1f} | {100 * s['grasp_success']:.1f} | {t[0]} | {t[1]} | {t[2]} |"
        )
    v = summary["verdicts"]
    lines += [
        "",
        f"Grasps judged by the physics (object held at the lift) and by the finger motor disagree on {v['disagreements']} of {v['grasps']} grasps (motor said held {v['motor_said_held']}, physics {v['physics_held']}).",
        "",
    ]
    return "\n".join(lines)
