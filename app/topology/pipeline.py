"""The topology stages after the force campaign (thesis ch. 7.2.2-7.2.3): read the campaign's
trials, find each trial's largest-blob series, cluster the successful and the failed trials,
turn the clusters into the plate's load case, run SIMP and write the STL. Each stage writes its
result into the output folder with the hash of what it was computed from, and a later run
reuses it when that hash is unchanged (a stopped run resumes at the stage it was in).

Files: ``analysis.json`` (threshold, clusters, load case), ``simp.npz`` (densities, history),
``scoop_optimised.stl``, ``fig_7_3.png`` (one time step's map, blobs, largest blob),
``fig_7_4.png`` (the clusters' x and y over time, success and failure), ``summary.json``.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from scoopcell.app.topology.config import TopologyConfig
from scoopcell.planners.contact_grid import ForceGrid
from scoopcell.planners.topology.force_maps import (
    ClusterRegion,
    blob_series,
    cluster_regions,
    cluster_trials,
    load_case,
)
from scoopcell.planners.topology.scoop_plate import (
    PlateLoadCase,
    PlateRegion,
    ScoopPlate,
    design_mesh,
    plate_design,
    scoop_plate_problem,
)
from scoopcell.planners.topology.simp import SimpSettings, optimise_compliance


def read_trials(campaign_dir: Path) -> list[tuple[dict[str, Any], dict[str, np.ndarray]]]:
    """Every finished trial of a force campaign folder: (result dict, arrays), in index order."""
    out = []
    for meta in sorted((campaign_dir / "trials").glob("*.json")):
        with np.load(meta.with_suffix(".npz")) as data:
            out.append((json.loads(meta.read_text()), {k: data[k] for k in data.files}))
    return out


def _digest(*parts: Any) -> str:
    h = hashlib.sha256()
    for p in parts:
        h.update(json.dumps(p, sort_keys=True, default=str).encode())
    return h.hexdigest()[:16]


def _campaign_digest(trials: list[tuple[dict[str, Any], dict[str, np.ndarray]]]) -> str:
    h = hashlib.sha256()
    for meta, arrays in trials:
        h.update(json.dumps(meta, sort_keys=True).encode())
        h.update(np.ascontiguousarray(arrays["object_maps_n"]).tobytes())
    return h.hexdigest()[:16]


def threshold_n(trials: list[tuple[dict[str, Any], dict[str, np.ndarray]]], min_threshold_n: float) -> float:
    """The largest force any finger put on the scoop over the campaign, at least ``min_threshold_n``."""
    finger = max((float(a["finger_maps_n"].max()) for _, a in trials if a["finger_maps_n"].size), default=0.0)
    return max(finger, min_threshold_n)


def _region_dict(c: ClusterRegion) -> dict[str, Any]:
    d = asdict(c)
    d["region"] = asdict(c.region)
    return d


def analyse(
    trials: list[tuple[dict[str, Any], dict[str, np.ndarray]]], grid: ForceGrid, cfg: TopologyConfig
) -> dict[str, Any]:
    """Threshold, blob series, the two cluster analyses and the load case, as a JSON-able dict."""
    thr = threshold_n(trials, cfg.analysis.min_threshold_n)
    groups: dict[str, list[np.ndarray]] = {"success": [], "failure": []}
    indices: dict[str, list[int]] = {"success": [], "failure": []}
    for meta, arrays in trials:
        trial_series = blob_series(arrays["object_maps_n"], grid, thr, cfg.analysis.upsample)
        if len(trial_series) == 0:
            continue  # the object never pressed the scoop above the threshold: nothing to learn where
        key = "success" if meta["success"] else "failure"
        groups[key].append(trial_series)
        indices[key].append(int(meta["index"]))
    out: dict[str, Any] = {"threshold_n": thr, "trials": len(trials)}
    regions: dict[str, list[ClusterRegion]] = {}
    for key, series in groups.items():
        analysis = cluster_trials(series, tuple(cfg.analysis.k_candidates), seed=cfg.seed)
        regions[key] = cluster_regions(series, analysis)
        out[key] = {
            "trials_with_blobs": len(series),
            "k": analysis.k,
            "ch_scores": {str(k): round(v, 3) for k, v in analysis.ch_scores.items()},
            "labels": analysis.labels.tolist(),
            "trial_indices": indices[key],
            "medoid_trials": [indices[key][int(m)] for m in analysis.medoids] if len(series) else [],
            "clusters": [_region_dict(c) for c in regions[key]],
        }
    case = load_case(regions["success"], regions["failure"])
    out["load_case"] = {
        "loads": [{"region": asdict(r), "force_n": f} for r, f in case.loads],
        "fixed": [asdict(r) for r in case.fixed],
    }
    return out


def load_case_of(analysis: dict[str, Any]) -> PlateLoadCase:
    """The load case an ``analysis.json`` holds."""
    lc = analysis["load_case"]
    return PlateLoadCase(
        loads=tuple((PlateRegion(**x["region"]), float(x["force_n"])) for x in lc["loads"]),
        fixed=tuple(PlateRegion(**r) for r in lc["fixed"]),
    )


def _cached_json(path: Path, key: str, compute: Callable[[], dict[str, Any]]) -> tuple[dict[str, Any], bool]:
    if path.exists():
        old = json.loads(path.read_text())
        if old.get("key") == key:
            return old, True
    value = {"key": key, **compute()}
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(value, indent=1))
    tmp.replace(path)
    return value, False


def optimise_plate(
    out_dir: Path, plate: ScoopPlate, case: PlateLoadCase, cfg: TopologyConfig, key: str, quiet: bool = True
) -> tuple[dict[str, Any], np.ndarray, bool]:
    """SIMP on the plate under the load case (cached in ``simp.npz`` under ``key``)."""
    path = out_dir / "simp.npz"
    if path.exists():
        with np.load(path) as data:
            if str(data["key"]) == key:
                meta = json.loads(str(data["meta"]))
                return meta, np.asarray(data["density"]), True
    s = cfg.simp
    settings = SimpSettings(s.volume_fraction, s.penalty, s.filter_radius_el, s.max_iterations, s.tolerance)
    t0 = time.perf_counter()

    def progress(i: int, c: float, change: float) -> None:
        if not quiet and (i == 1 or i % 10 == 0):
            print(
                f"SIMP iteration {i}/{s.max_iterations}: compliance {c:.4g} J, change {change:.4f}",
                flush=True,
            )

    result = optimise_compliance(scoop_plate_problem(plate, case), settings, progress)
    meta = {
        "compliance_j": result.compliance_j,
        "iterations": result.iterations,
        "converged": result.converged,
        "volume_fraction": result.volume_fraction,
        "simp_s": round(time.perf_counter() - t0, 1),
        "shape_el": list(plate.shape_el),
    }
    tmp = path.with_name("simp.tmp.npz")
    np.savez_compressed(
        tmp,
        key=key,
        meta=json.dumps(meta),
        density=result.density,
        history=np.asarray(result.compliance_history_j),
    )
    tmp.replace(path)
    return meta, result.density, False


def design_topology(
    campaign_dir: Path, out_dir: Path, cfg: TopologyConfig, plate: ScoopPlate, quiet: bool = True
) -> dict[str, Any]:
    """Analysis → SIMP → STL (and the figures) from a finished campaign; the summary."""
    from scoopcell.app.topology.figures import plot_clusters, plot_one_map

    trials = read_trials(campaign_dir)
    if not trials:
        raise ValueError(f"{campaign_dir}: no finished trials to analyse")
    grid = ForceGrid(cfg.sensing.grid_rows, cfg.sensing.grid_cols, plate.width_m, plate.length_m)
    analysis_key = _digest(_campaign_digest(trials), cfg.analysis.model_dump(), cfg.seed, asdict(grid))
    analysis, analysis_cached = _cached_json(
        out_dir / "analysis.json", analysis_key, lambda: analyse(trials, grid, cfg)
    )
    case = load_case_of(analysis)
    if not case.loads:
        raise ValueError(
            f"{campaign_dir}: no successful grasp pressed the scoop above the threshold: nothing to load"
        )
    simp_key = _digest(analysis_key, cfg.simp.model_dump(), asdict(plate))
    simp, density, simp_cached = optimise_plate(out_dir, plate, case, cfg, simp_key, quiet)
    mesh = design_mesh(plate, density)
    mesh.export(out_dir / "scoop_optimised.stl")
    # the two plates the simulation mounts for Table 7.2: the optimised one and the original (solid)
    for name, field in (("optimal", density), ("original", np.ones_like(density))):
        design = plate_design(plate, field, name)
        (out_dir / f"scoop_{name}.json").write_text(design.model_dump_json(indent=1))
    # the figures redo every trial's blob series (a minute or two for 600 trials): only when
    # the analysis changed or a figure is missing
    figures = (out_dir / "fig_7_3.png", out_dir / "fig_7_4.png")
    if not analysis_cached or not all(f.exists() for f in figures):
        plot_one_map(figures[0], trials, grid, analysis)
        plot_clusters(figures[1], trials, grid, analysis)
    summary = {
        "campaign": {"success": sum(bool(m["success"]) for m, _ in trials), "trials": len(trials)},
        "threshold_n": analysis["threshold_n"],
        "success_clusters": {"k": analysis["success"]["k"], "clusters": analysis["success"]["clusters"]},
        "failure_clusters": {"k": analysis["failure"]["k"], "clusters": analysis["failure"]["clusters"]},
        "simp": simp,
        "stl": {
            "path": str(out_dir / "scoop_optimised.stl"),
            "watertight": bool(mesh.is_watertight),
            "volume_m3": float(mesh.volume),
            "plate_volume_m3": plate.width_m * plate.length_m * plate.thickness_m,
        },
        "designs": {n: str(out_dir / f"scoop_{n}.json") for n in ("optimal", "original")},
        "cached": {"analysis": analysis_cached, "simp": simp_cached},
    }
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=1))
    return summary
