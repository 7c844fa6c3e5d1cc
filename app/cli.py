"""The ``scoopcell`` command line.

Exit codes: 0 success, 1 a failure at run time (the task was not done), 2 bad input (bad
arguments or configuration; the message names the file and the field).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict
from pathlib import Path

from app.config import ConfigError, load_task

DEFAULT_TASK = Path("config/tasks/tray_assembly.yaml")
EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse exits 2 on bad arguments, as we want
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _cmd_run(args: argparse.Namespace) -> int:
    from app.resume import NothingToResume, read_resume_point
    from app.sim_service import DevicesNotFound
    from app.tray_run import run_tray_task

    say = (lambda line: print(line, file=sys.stderr)) if not args.quiet else (lambda line: None)
    resume = None
    if args.resume:
        try:
            resume = read_resume_point(Path(args.resume))
        except NothingToResume as e:
            print(f"scoopcell run: cannot resume: {e}", file=sys.stderr)
            return EXIT_BAD_INPUT
        resolved = resume.resolved
        runs_dir = resume.run_dir.parent
        say(
            f"scoopcell run: resuming {resume.run_dir.name} ({resume.remaining} item(s) left; "
            f"it stopped in {resume.interrupted_state or 'its start'})"
        )
    else:
        resolved = load_task(Path(args.config), overrides={"seed": args.seed})
        runs_dir = Path(args.runs_dir or resolved.task.runs_dir)
        wanted = ", ".join(f"{o.count} {o.item} → {o.target}" for o in resolved.task.order)
        say(f"scoopcell run: {wanted} (seed {resolved.task.seed})")
    try:
        summary = run_tray_task(
            resolved, runs_dir, gui=args.gui, printer=say, connect=args.connect, resume=resume
        )
    except DevicesNotFound as e:
        print(f"scoopcell run: {e}", file=sys.stderr)
        return EXIT_FAILED
    if args.json:
        print(json.dumps(asdict(summary)))
    else:
        print(f"{'DONE' if summary.success else 'NOT DONE'}: the tray order ended {summary.final_state}")
        for line in summary.order:
            print(f"  {line['placed']}/{line['wanted']} {line['item']} in the {line['target']}")
        for target, kinds in summary.placed.items():
            extra = {
                k: v
                for k, v in kinds.items()
                if not any(o["item"] == k and o["target"] == target for o in summary.order)
            }
            for k, v in extra.items():
                print(f"  also {v} {k} in the {target} (not ordered there)")
        lost = [name for name, where in summary.items_final.items() if where in ("dropped", "gripper")]
        if lost:
            print(f"  lost on the way: {', '.join(f'{n} ({summary.items_final[n]})' for n in lost)}")
        for nd in summary.not_done:
            print(f"  not done: {nd}")
        print(
            f"  simulated {summary.sim_time_s:.1f} s in {summary.wall_time_s:.1f} s wall (x{summary.realtime_factor:.1f}); "
            f"run folder {runs_dir / summary.run_id}"
        )
    return EXIT_OK if summary.success else EXIT_FAILED


def _cmd_trials(args: argparse.Namespace) -> int:
    from app import trials as tr
    from app.config import read_yaml

    raw = read_yaml(Path(args.config))
    if isinstance(raw, dict) and raw.get("kind") == "ssg_scoop_grasp":
        return _cmd_ssg_trials(args)
    cfg, path = tr.load_trials(Path(args.config), args.cell, args.items)
    if args.seed is not None:
        cfg = cfg.model_copy(update={"seed": args.seed})
    specs = tr.plan_trials(cfg, path, args.trials_per_condition)
    workers = args.workers or tr.default_workers()
    where = f"Ray at {args.ray}" if args.ray else f"{workers} worker(s)"
    print(f"scoopcell trials: {len(specs)} trials on {where}", file=sys.stderr)
    results = tr.run_campaign(specs, workers, None if args.quiet else tr.print_progress, args.ray)
    summary = tr.summarise(results, cfg)
    out = Path(args.out)
    tr.write_outputs(out, summary, results, args.trials_per_condition or cfg.trials_per_condition)
    if args.json:
        print(json.dumps(summary))
    else:
        print((out / "results.md").read_text())
        print(f"results in {out}/ (results.json, results.csv, results.md, plots)")
    return EXIT_OK


def _cmd_ssg_trials(args: argparse.Namespace) -> int:
    from app import ssg_trials as st
    from app import trials as tr

    path = Path(args.config)
    cfg = st.load_ssg_trials(path, args.cell)
    if args.seed is not None:
        cfg = cfg.model_copy(update={"seed": args.seed})
    specs = st.plan_ssg_trials(cfg, path, args.trials_per_condition)
    workers = args.workers or tr.default_workers()
    where = f"Ray at {args.ray}" if args.ray else f"{workers} worker(s)"
    print(
        f"scoopcell trials: {len(specs)} scoop-grasp trials (Experiment {cfg.experiment}) on {where}",
        file=sys.stderr,
    )
    results = tr.run_campaign(
        specs,
        workers,
        None if args.quiet else tr.print_progress,
        args.ray,
        runner=st.run_ssg_trial,
        successes=lambda r: int(r.success),
    )
    summary = st.summarise_ssg(results, cfg)
    out = Path(args.out)
    st.write_ssg_outputs(out, summary, results, cfg)
    if args.json:
        print(json.dumps(summary))
    else:
        print((out / "results.md").read_text())
        print(f"results in {out}/ (results.json, results.csv, results.md)")
    return EXIT_OK


def _cmd_serve(args: argparse.Namespace) -> int:
    from app.serve_process import run_service_process

    return run_service_process(
        Path(args.config),
        args.cell_id,
        args.listen,
        args.connect,
        args.runs_dir,
        say=lambda m: print(m, file=sys.stderr, flush=True),
    )


def _cmd_ctl(args: argparse.Namespace) -> int:
    import zenoh

    from app import ctl
    from devices.zenoh_config import ZenohSettings, make_zenoh_config

    body: dict | None = None
    if args.verb == "start":
        if args.resume:
            body = {"resume": args.resume}
        elif args.order:
            body = ctl.order_payload(Path(args.order))
        else:
            print("scoopcell ctl: start needs ORDER.yaml or --resume RUN_DIR", file=sys.stderr)
            return EXIT_BAD_INPUT
    elif args.verb == "confirm" and args.override:
        body = {"override": args.override}
    z = ZenohSettings(connect=args.connect or [], listen=["tcp/127.0.0.1:0"])
    with zenoh.open(make_zenoh_config(z)) as session:
        reply = ctl.send(session, args.cell_id, args.verb, body, args.timeout_s)
    if reply is None:
        print(f"scoopcell ctl: no controller of cell {args.cell_id!r} answered", file=sys.stderr)
        return ctl.EXIT_NO_ANSWER
    if args.json:
        print(json.dumps(reply))
    else:
        if not reply.get("ok"):
            print(f"refused: {reply.get('error')}")
        elif args.verb != "status":
            print(f"ok: {args.verb}" + (f" (run {reply['run_id']})" if reply.get("run_id") else ""))
        print("\n".join(ctl.describe(reply.get("state") or {})))
    return ctl.EXIT_OK if reply.get("ok") else ctl.EXIT_REFUSED


def _cmd_plan(args: argparse.Namespace) -> int:
    from planners.scoop_grasp import plan_scoop_grasp
    from planners.ssg_objects import grasp_objects

    objects = grasp_objects()
    if args.object not in objects:
        print(
            f"scoopcell plan: unknown object {args.object!r} (known: {', '.join(objects)})", file=sys.stderr
        )
        return EXIT_BAD_INPUT
    plan = plan_scoop_grasp(objects[args.object], args.objective, args.plane, seed=args.seed)
    if args.json:
        print(json.dumps(asdict(plan)))
    else:
        x = plan.x
        print(
            f"{plan.object} on the {plan.plane} ({plan.objective}): θR {math.degrees(x['theta_r_rad']):.1f}°, "
            f"θL {math.degrees(x['theta_l_rad']):.1f}°, d {1e3 * x['d_m']:.1f} mm, "
            f"γ {math.degrees(x['gamma_rad']):.1f}°, α {math.degrees(x['alpha_rad']):.1f}°"
        )
        print(
            f"  fitness {plan.fitness:.3f} (GII {plan.gii:.3f}, A_scoop/A_tot {plan.area_ratio:.3f}); "
            f"{plan.generations} generations, {plan.evaluations} evaluations in {plan.time_s:.2f} s"
        )
    return EXIT_OK


def _cmd_grasp(args: argparse.Namespace) -> int:
    from app.grasp_run import run_grasp
    from planners.ssg_objects import grasp_objects

    if args.object not in grasp_objects():
        print(
            f"scoopcell grasp: unknown object {args.object!r} (known: {', '.join(grasp_objects())})",
            file=sys.stderr,
        )
        return EXIT_BAD_INPUT
    s = run_grasp(
        Path(args.config),
        args.object,
        args.plane,
        args.against_wall,
        math.radians(args.yaw_deg),
        args.seed,
        Path(args.runs_dir),
        args.connect,
    )
    if args.json:
        print(json.dumps(s))
    else:
        why = "" if s["success"] else f" (in {s['failed_in']}: {s['reason']})"
        print(
            f"scoop grasp of the {s['object']}: {s['outcome']}{why}; plane {s['plane']}; {s['duration_s']} s"
        )
        print(f"  states: {' → '.join(f'{st}:{o}' for st, o in s['trace'])}")
        print(f"  run folder {Path(args.runs_dir) / s['run_id']}")
    return EXIT_OK if s["success"] else EXIT_FAILED


def _cmd_sim(args: argparse.Namespace) -> int:
    from app.config import read_yaml
    from app.sim_process import run_sim_process, run_ssg_sim_process
    from planners.ssg_objects import grasp_objects

    raw = read_yaml(Path(args.config))
    if (
        isinstance(raw, dict)
        and isinstance(raw.get("gripper"), dict)
        and raw["gripper"].get("model") == "ssg"
    ):
        unknown = [o for o in args.object or [] if o not in grasp_objects()]
        if unknown:
            print(
                f"scoopcell sim: unknown object {unknown[0]!r} (known: {', '.join(grasp_objects())})",
                file=sys.stderr,
            )
            return EXIT_BAD_INPUT
        return run_ssg_sim_process(
            Path(args.config),
            args.cell_id,
            args.listen,
            args.gui,
            args.seed,
            args.object or [],
            say=lambda m: print(m, file=sys.stderr),
        )

    return run_sim_process(
        Path(args.config),
        args.cell_id,
        args.listen,
        args.gui,
        args.seed,
        say=lambda m: print(m, file=sys.stderr),
    )


def _board(text: str) -> tuple[int, int]:
    try:
        c, r = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"board must be COLSxROWS inner corners, e.g. 9x6, not {text!r}"
        ) from None
    return c, r


def _cmd_calibrate(args: argparse.Namespace) -> int:
    from app.calibrate_camera import images_from_folder, images_from_stream, run_calibration

    try:
        if args.images:
            images = images_from_folder(Path(args.images))
        else:
            images = images_from_stream(
                args.url, args.frames, args.interval_s, say=lambda m: print(m, file=sys.stderr)
            )
        cal = run_calibration(images, args.board, args.square_m, Path(args.out))
    except ValueError as e:
        print(f"scoopcell calibrate: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.json:
        print(json.dumps(asdict(cal)))
    else:
        print(
            f"calibrated from {cal.views} views: fx={cal.fx_px:.1f} fy={cal.fy_px:.1f} cx={cal.cx_px:.1f} cy={cal.cy_px:.1f} px, RMS {cal.rms_px:.3f} px -> {args.out}"
        )
    return EXIT_OK


def _cmd_device(args: argparse.Namespace) -> int:
    from app.config import load_cell
    from app.device_process import NoSuchBackend, run_device_process

    cell = load_cell(Path(args.config))
    if args.cell_id:
        cell = cell.model_copy(update={"cell_id": args.cell_id})
    overrides = {"backend": args.backend, "port": args.port, "host": args.host, "url": args.url}
    overrides = {k: v for k, v in overrides.items() if v is not None}
    try:
        return run_device_process(
            cell, args.kind, overrides, args.listen, say=lambda m: print(m, file=sys.stderr)
        )
    except NoSuchBackend as e:
        print(f"scoopcell device: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _cmd_diagram(args: argparse.Namespace) -> int:
    from app.diagram import MACHINES, mermaid

    names = list(MACHINES) if args.machine == "all" else [args.machine]
    text = "\n".join(f"```mermaid\n{mermaid(n)}\n```" if args.markdown else mermaid(n) for n in names)
    if args.out:
        Path(args.out).write_text(text + "\n", encoding="utf-8")
    else:
        print(text)
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    p = _Parser(prog="scoopcell", description="Food-tray assembly cell controller for scoop grippers.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = sub.add_parser("run", help="run a tray order from a task YAML file (default: the simulated tray)")
    run.add_argument("config", nargs="?", default=str(DEFAULT_TASK), help="task YAML file")
    run.add_argument("--seed", type=int, default=None, help="override the task's seed")
    run.add_argument(
        "--runs-dir", default=None, help="where to create the run folder (default: the task's runs_dir)"
    )
    run.add_argument("--gui", action="store_true", help="open the PyBullet window to watch")
    run.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    run.add_argument("--quiet", action="store_true", help="no progress lines")
    run.add_argument(
        "--connect",
        action="append",
        default=None,
        metavar="ENDPOINT",
        help="the devices are served elsewhere (scoopcell sim / scoopcell device) at this zenoh endpoint",
    )
    run.add_argument(
        "--resume", default=None, metavar="RUN_DIR", help="continue an unfinished run (e.g. after a crash)"
    )
    run.set_defaults(func=_cmd_run)
    srv = sub.add_parser("serve", help="the cell controller as a service, commanded over zenoh")
    srv.add_argument("config", help="task YAML file: the cell, the items, what the sources hold")
    srv.add_argument("--cell-id", default=None, help="override the cell file's cell_id")
    srv.add_argument(
        "--listen", action="append", default=None, help="zenoh endpoint to listen on (repeatable)"
    )
    srv.add_argument(
        "--connect", action="append", default=None, help="zenoh endpoint of the devices (repeatable)"
    )
    srv.add_argument("--runs-dir", default=None, help="where run folders go (default: the task's runs_dir)")
    srv.set_defaults(func=_cmd_serve)
    ctl_p = sub.add_parser("ctl", help="command a running cell service (what a supervisor does)")
    ctl_p.add_argument(
        "verb", choices=["status", "start", "pause", "resume", "abort", "estop", "confirm", "reset"]
    )
    ctl_p.add_argument("order", nargs="?", default=None, help="start: an order (or task) YAML file")
    ctl_p.add_argument("--resume", default=None, metavar="RUN_DIR", help="start: resume this run instead")
    ctl_p.add_argument(
        "--override", default=None, metavar="OUTCOME", help="confirm: take this outcome instead"
    )
    ctl_p.add_argument("--cell-id", default="cell1")
    ctl_p.add_argument(
        "--connect", action="append", default=None, help="zenoh endpoint of the service (repeatable)"
    )
    ctl_p.add_argument("--timeout-s", type=float, default=5.0)
    ctl_p.add_argument("--json", action="store_true", help="print the reply as it came")
    ctl_p.set_defaults(func=_cmd_ctl)
    tri = sub.add_parser("trials", help="seeded simulated competition trials (thesis Table 8.1)")
    tri.add_argument("config", help="trials YAML file, e.g. config/trials/competition.yaml")
    tri.add_argument("--items", default=None, help="items file to use instead of the config's")
    tri.add_argument("--cell", default=None, help="cell file to use instead of the config's")
    tri.add_argument(
        "--trials-per-condition", type=int, default=None, help="shorten (or lengthen) the protocol"
    )
    tri.add_argument(
        "--seed", type=int, default=None, help="draw the trials from this seed instead of the config's"
    )
    tri.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    tri.add_argument(
        "--ray",
        default=None,
        metavar="ADDRESS",
        help="run on a Ray cluster (local: a private one on 127.0.0.1)",
    )
    tri.add_argument("--out", default="runs/trials", help="output folder (default runs/trials)")
    tri.add_argument("--json", action="store_true", help="print the Table 8.1 counts as one JSON object")
    tri.add_argument("--quiet", action="store_true", help="no progress bar")
    tri.set_defaults(func=_cmd_trials)
    plan = sub.add_parser("plan", help="run a planner and print its plan")
    plan.add_argument("what", choices=["scoop-grasp"])
    plan.add_argument("--object", required=True, help="a Table 3.3 object, e.g. apple, chips_can")
    plan.add_argument(
        "--plane", choices=["table", "wall"], default="table", help="the plane the scoop slides on"
    )
    plan.add_argument("--objective", choices=["f_o1", "f_o2"], default="f_o2")
    plan.add_argument("--seed", type=int, default=0)
    plan.add_argument("--json", action="store_true")
    plan.set_defaults(func=_cmd_plan)
    gr = sub.add_parser("grasp", help="one Soft ScoopGripper scoop grasp on the SSG bench (thesis ch. 3)")
    gr.add_argument("config", help="SSG bench file, e.g. config/cells/ssg_iiwa.yaml")
    gr.add_argument("--object", required=True, help="a Table 3.3 object, e.g. spring_clamp")
    gr.add_argument("--plane", choices=["table", "wall", "auto"], default="table")
    gr.add_argument("--against-wall", action="store_true", help="put the object against the wall")
    gr.add_argument("--yaw-deg", type=float, default=0.0, help="the object's yaw on the table")
    gr.add_argument("--seed", type=int, default=0)
    gr.add_argument("--runs-dir", default="runs")
    gr.add_argument("--connect", action="append", default=None, help="drive a bench served elsewhere")
    gr.add_argument("--json", action="store_true")
    gr.set_defaults(func=_cmd_grasp)
    sim = sub.add_parser(
        "sim", help="serve the simulated cell's devices as zenoh nodes (one process, one world)"
    )
    sim.add_argument("config", help="cell YAML file, or a task file whose item is placed in its source")
    sim.add_argument("--cell-id", default=None, help="override the cell file's cell_id")
    sim.add_argument(
        "--listen", action="append", default=None, help="zenoh endpoint to listen on (repeatable)"
    )
    sim.add_argument("--seed", type=int, default=None)
    sim.add_argument("--gui", action="store_true")
    sim.add_argument(
        "--object",
        action="append",
        default=None,
        help="SSG bench: a Table 3.3 object to put on the table (repeatable)",
    )
    sim.set_defaults(func=_cmd_sim)
    dev = sub.add_parser("device", help="run one real device driver as a zenoh node")
    dev.add_argument("kind", choices=["arm", "gripper", "camera", "ft"])
    dev.add_argument("--config", required=True, help="cell YAML file with a devices: section")
    dev.add_argument("--backend", default=None, help="must match the cell file's devices.<kind>.backend")
    dev.add_argument("--port", default=None, help="serial port (gripper)")
    dev.add_argument("--host", default=None, help="robot / sensor address (arm, ft)")
    dev.add_argument("--url", default=None, help="stream address (camera)")
    dev.add_argument("--cell-id", default=None)
    dev.add_argument(
        "--listen", action="append", default=None, help="zenoh endpoint to listen on (repeatable)"
    )
    dev.set_defaults(func=_cmd_device)
    dia = sub.add_parser("diagram", help="write the state machines as mermaid")
    dia.add_argument("machine", nargs="?", default="all", choices=["all", "cell"])
    dia.add_argument("--markdown", action="store_true", help="wrap each diagram in a ```mermaid fence")
    dia.add_argument("--out", default=None, help="file to write (default: standard output)")
    dia.set_defaults(func=_cmd_diagram)
    cal = sub.add_parser("calibrate", help="calibrate a device (camera: chessboard intrinsics)")
    cal.add_argument("what", choices=["camera"])
    src = cal.add_mutually_exclusive_group(required=True)
    src.add_argument("--images", help="folder of chessboard images")
    src.add_argument("--url", help="live stream (rtsp:// or http:// MJPEG)")
    cal.add_argument("--frames", type=int, default=15, help="frames to grab from --url")
    cal.add_argument("--interval-s", type=float, default=1.0, help="seconds between grabbed frames")
    cal.add_argument("--board", type=_board, default=(9, 6), help="inner corners COLSxROWS (default 9x6)")
    cal.add_argument("--square-m", type=float, default=0.025, help="chessboard square size in metres")
    cal.add_argument("--out", required=True, help="calibration file to write (JSON)")
    cal.add_argument("--json", action="store_true")
    cal.set_defaults(func=_cmd_calibrate)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``scoopcell`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except ConfigError as e:
        print(f"scoopcell: bad configuration:\n{e}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
