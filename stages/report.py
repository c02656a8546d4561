"""Report: ``metrics.json`` — counts in/out/rejected per stage, reject reasons, T~ statistics, split
sizes, and the end-to-end account (every scene is in a shard or in exactly one stage's ledger).
Timings of the last full run of each stage go to ``timings.json`` (they vary run to run; the metrics
do not)."""

from __future__ import annotations

import collections
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow.compute as pc
import pyarrow.parquet as pq

from pipeline.runner import RunSummary, Selection, Stage
from pipeline.store import ChunkStore, write_json
import schemas

CHUNKED = ("scenes", "dedup", "render", "ground", "grasp", "filter", "split")


@dataclass(frozen=True)
class ReportConfig:
    metrics: str = "metrics.json"
    timings: str = "timings.json"


def _quantiles(values: np.ndarray) -> dict[str, float]:
    if len(values) == 0:
        return {}
    q = np.quantile(values, [0.05, 0.25, 0.5, 0.75, 0.95])
    return {"p05": float(q[0]), "p25": float(q[1]), "median": float(q[2]), "p75": float(q[3]), "p95": float(q[4]),
            "mean": float(values.mean())}


def build_metrics(data_dir: Path) -> dict:
    data_dir = Path(data_dir)
    stages, first_reject = {}, {}
    for name in CHUNKED + ("shard",):
        store = ChunkStore(data_dir / name)
        chunks = store.chunks()
        if not chunks:
            raise FileNotFoundError(f"report: stage '{name}' has no output in {store.root}; run the pipeline first")
        entry = {"in": 0, "out": 0, "rejected": 0, "reasons": collections.Counter(), "item_reasons": collections.Counter()}
        for k in chunks:
            m = store.manifest(k)
            entry["in"] += m["n_in"]
            entry["out"] += m["n_out"]
            entry["rejected"] += m["n_rejected"]
            entry["reasons"].update(m["reasons"])
            entry["item_reasons"].update(m["item_reasons"])
            rej = store.read_rejects(k)
            for sid in pc.filter(rej.column("id"), pc.is_null(rej.column("item"))).to_pylist():
                if sid in first_reject:
                    raise ValueError(f"report: sample {sid} rejected by both {first_reject[sid]} and {name}")
                first_reject[sid] = name
        entry["reasons"] = dict(sorted(entry["reasons"].items()))
        entry["item_reasons"] = dict(sorted(entry["item_reasons"].items()))
        entry["balanced"] = entry["in"] == entry["out"] + entry["rejected"]
        stages[name] = entry
    order = CHUNKED + ("shard",)
    for a, b in zip(order, order[1:]):
        if stages[a]["out"] != stages[b]["in"]:
            raise ValueError(f"report: {a} put out {stages[a]['out']} samples but {b} took in {stages[b]['in']}")

    torque, positive, per_sample_pos = [], 0, []
    fstore = ChunkStore(data_dir / "filter")
    for k in fstore.chunks():
        t = fstore.read(k, ["grasps", "n_positive"])
        flat = pc.list_flatten(t.column("grasps"))
        torque.append(flat.combine_chunks().field("torque").to_numpy(zero_copy_only=False))
        per_sample_pos.append(t.column("n_positive").to_numpy())
    torque = np.concatenate(torque) if torque else np.zeros(0)
    pos = torque[torque > 0]
    per_sample_pos = np.concatenate(per_sample_pos) if per_sample_pos else np.zeros(0)
    nearest = []
    dstore = ChunkStore(data_dir / "dedup")
    for k in dstore.chunks():
        col = dstore.read(k, ["nearest_score"]).column("nearest_score").to_numpy(zero_copy_only=False)
        nearest.append(col[~np.isnan(col.astype(np.float64))])
    nearest = np.concatenate(nearest) if nearest else np.zeros(0)
    cats = json.loads((data_dir / "split" / "categories.json").read_text())["categories"]
    shard_manifest = ChunkStore(data_dir / "shard").manifest(0)
    scenes = stages["scenes"]["in"]
    rejected = sum(s["rejected"] for s in stages.values())
    return {
        "stages": stages,
        "accounting": {
            "scenes": scenes,
            "in_shards": stages["shard"]["out"],
            "rejected": rejected,
            "rejected_by_stage": {n: s["rejected"] for n, s in stages.items()},
            "complete": scenes == stages["shard"]["out"] + rejected,
        },
        "dedup": {"kept_nearest_F1": _quantiles(nearest.astype(np.float64)),
                  "dropped": stages["dedup"]["rejected"]},
        "torque": {
            "grasps": int(len(torque)),
            "positive": int(len(pos)),
            "positive_fraction": float(len(pos) / len(torque)) if len(torque) else 0.0,
            "negative_minus_one_over_r": int((torque < 0).sum()),
            "zero": int((torque == 0).sum()),
            "positive_T": _quantiles(pos),
            "positive_per_sample": _quantiles(per_sample_pos.astype(np.float64)),
        },
        "split": {
            "images": shard_manifest["counts"],
            "categories": {"total": len(cats), "base": sum(c["side"] == "base" for c in cats),
                           "new": sum(c["side"] == "new" for c in cats)},
            "objects": {"base": sum(c["objects"] for c in cats if c["side"] == "base"),
                        "new": sum(c["objects"] for c in cats if c["side"] == "new")},
        },
    }


class ReportStage(Stage):
    name = "report"
    config_cls = ReportConfig
    schema = schemas.REJECTS
    sink = True

    def run_sink(self, data_dir: Path, out_dir: Path | None, selection: Selection, progress: bool = True) -> RunSummary:
        t0 = time.perf_counter()
        metrics = build_metrics(Path(data_dir))
        write_json(metrics, Path(self.config.metrics))
        logs = {p.stem: json.loads(p.read_text()) for p in sorted((Path(data_dir) / "_logs").glob("*.json"))}
        write_json(logs, Path(self.config.timings))
        s = RunSummary(self.name, Path(self.config.metrics))
        s.n_in = s.n_out = metrics["accounting"]["scenes"]
        s.seconds = time.perf_counter() - t0
        return s


STAGE = ReportStage
