"""``scoopcell trials TRIALS``: a seeded simulated campaign of the system the file's ``kind:``
names, on worker processes or Ray, into its own folder (``runs/trials/<file name>`` unless
``--out``). Exit code 1 when a trial crashed (the campaign did not run whole)."""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

from scoopcell.app.cli.common import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_OK,
    Subparsers,
    positive_int,
    recording_refused,
    to_stderr,
)
from scoopcell.app.config.kinds import find_config, read_kind


def register(sub: Subparsers) -> None:
    """Add ``trials`` to the command line."""
    tri = sub.add_parser(
        "trials", help="seeded simulated campaigns (Table 8.1, Table 3.4) by the file's kind"
    )
    tri.add_argument("config", help="trials YAML file, e.g. config/trials/competition.yaml")
    tri.add_argument(
        "--items",
        default=None,
        help="tray: an items file (a menu) to test instead of the config's: every item in it",
    )
    tri.add_argument(
        "--menu",
        default=None,
        metavar="random:N",
        help="tray: test N items drawn from the seed (shape family, size, mass, friction, softness, "
        "colour; written to <out>/menu.yaml)",
    )
    tri.add_argument(
        "--objects",
        default=None,
        help="scoop grasp: objects file to use instead of the config's (all its objects)",
    )
    tri.add_argument(
        "--object", action="append", default=None, help="scoop grasp: only this object (repeatable)"
    )
    tri.add_argument("--cell", default=None, help="cell file to use instead of the config's")
    tri.add_argument(
        "--trials-per-condition", type=positive_int, default=None, help="shorten (or lengthen) the protocol"
    )
    tri.add_argument(
        "--seed", type=int, default=None, help="draw the trials from this seed instead of the config's"
    )
    tri.add_argument(
        "--workers", type=positive_int, default=None, help="worker processes (default: all cores)"
    )
    tri.add_argument(
        "--ray",
        default=None,
        metavar="ADDRESS",
        help="run on a Ray cluster (local: a private one on 127.0.0.1; needs the 'ray' extra)",
    )
    tri.add_argument("--out", default=None, help="output folder (default runs/trials/<trials file name>)")
    tri.add_argument("--json", action="store_true", help="print the summary counts as one JSON object")
    tri.add_argument("--quiet", action="store_true", help="no progress lines")
    tri.add_argument(
        "--record",
        action="store_true",
        help="record every trial for rerun's viewer (<out>/recordings/trial-NNNN.rrd; scoopcell view)",
    )
    tri.set_defaults(func=trials_command)


def trials_command(args: argparse.Namespace) -> int:
    """Load, plan, run, summarise and write one campaign."""
    from scoopcell.app.campaigns.engine import (
        CampaignOptions,
        TrialProgress,
        crashed,
        default_workers,
        run_campaign,
    )
    from scoopcell.app.campaigns.registry import campaign_for

    if why := recording_refused(args.record):
        to_stderr(f"scoopcell trials: --record: {why}")
        return EXIT_BAD_INPUT
    path = find_config(Path(args.config))
    kind = read_kind(path)
    try:
        campaign = campaign_for(kind)
    except KeyError as e:
        hint = " (its test runs with `scoopcell declutter eval`)" if kind == "declutter" else ""
        to_stderr(f"scoopcell trials: {path}: {e.args[0]}{hint}")
        return EXIT_BAD_INPUT
    out = Path(args.out) if args.out else Path("runs") / "trials" / path.stem
    items = args.items
    if args.menu is not None:
        try:
            items = str(write_random_menu(args.menu, args.items, args.seed, out))
        except ValueError as e:
            to_stderr(f"scoopcell trials: {e}")
            return EXIT_BAD_INPUT
    options = CampaignOptions(
        args.cell,
        items,
        args.seed,
        args.trials_per_condition,
        args.objects,
        tuple(args.object) if args.object else None,
    )
    cfg = campaign.load(path, options)
    specs = campaign.plan(cfg, path, None)
    if args.record and specs and "record_path" not in {f.name for f in dataclasses.fields(specs[0])}:
        to_stderr(
            f"scoopcell trials: --record: {campaign.kind} trials do not record (their force maps are kept)"
        )
        return EXIT_BAD_INPUT
    if args.record:  # one recording per trial, so that a failed one can be looked at
        rec_dir = (out / "recordings").resolve()
        specs = [dataclasses.replace(s, record_path=str(rec_dir / f"trial-{s.index:04d}.rrd")) for s in specs]
    workers = args.workers or default_workers()
    where = f"Ray at {args.ray}" if args.ray else f"{workers} worker(s)"
    to_stderr(f"scoopcell trials: {campaign.describe(cfg, len(specs))} on {where}")
    progress = None if args.quiet else TrialProgress()
    try:
        results = run_campaign(
            specs, workers, progress, args.ray, runner=campaign.run_trial, successes=campaign.successes
        )
    finally:
        if progress is not None:
            progress.close()
    summary = campaign.summarise(results, cfg)
    campaign.write_outputs(out, summary, results, cfg)
    if args.json:
        print(json.dumps(summary))
    else:
        print((out / "results.md").read_text())
        written = ", ".join(sorted(f.name for f in out.glob("results*") if f.is_file()))
        print(f"results in {out}/ ({written})")
    bad = crashed(results)
    if bad:
        to_stderr(f"scoopcell trials: {len(bad)} trial(s) crashed, e.g. #{bad[0].index}: {bad[0].error}")
        return EXIT_FAILED
    return EXIT_OK


def write_random_menu(menu: str, items: str | None, seed: int | None, out: Path) -> Path:
    """``--menu random:N``: draw the menu from ``--seed`` (0 when not given) into
    ``<out>/menu.yaml`` and return its path; ValueError for a malformed value or with
    ``--items`` (one menu at a time)."""
    import yaml

    from scoopcell.app.tray.random_menu import parse_menu, random_menu

    if items is not None:
        raise ValueError("--menu and --items: give one menu")
    n = parse_menu(menu)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "menu.yaml"
    header = f"# scoopcell trials --menu {menu} --seed {seed or 0}: drawn, not measured food\n"
    path.write_text(header + yaml.safe_dump(random_menu(n, seed or 0), sort_keys=False))
    return path.resolve()
