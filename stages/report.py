"""Report: ``metrics.json`` — counts in/out/rejected per stage, reject reasons, T~ statistics, split
sizes, the language of the kept scenes (description lengths, object and part vocabulary: the paper's
Fig. 2b and 2c), and the end-to-end account (every scene is in a shard or in exactly one stage's ledger).
``summary.json`` holds the few headline figures of it that runs are compared by (:func:`headline`: what
``dvc metrics show``, ``dvc metrics diff`` and ``dvc exp show`` display; metrics.json has about 1,900
keys once flattened). Timings of the last full run of each stage go to ``timings.json``; they vary run
to run, so the file is written for people and is no output of the stage (no hash of it is recorded). ``report.plots_dir`` (``report/``) gets PNG plots of these numbers and of the filter's T~, each
with a CSV table of the plotted values (:mod:`stages.report_plots`), and ``preview.png``: a contact sheet
of ``report.preview`` samples of the shards (:mod:`dataset.preview`)."""

from __future__ import annotations

import collections
import json
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyarrow.compute as pc

from pipeline.chunk import WorkerState
from pipeline.config import require
from pipeline.stage import SinkContext, SinkStage
from pipeline.store import ChunkStore, write_json
from stages.filter import NEGATIVE_REASONS

CHUNKED = ("scenes", "dedup", "render", "ground", "grasp", "filter", "split")
REVIEW_REASONS = ("blank_image", "low_clip_score", "implausible_size", "objects_missing")  # stages/ground/review.py
LANGUAGE_TOP = 25  # object and part names kept in metrics.json, most frequent first
CHUNKS_PER_TASK = 16  # chunks whose figures one report task reads


@dataclass(frozen=True)
class ReportConfig:
    """Where the report goes. ``plots_dir`` gets the PNG plots, a CSV table of the plotted values beside
    each one (what ``dvc plots`` reads) and ``preview.png``: ``preview`` samples of the shards drawn with
    seed ``preview_seed`` (0 = no preview). ``top_n`` names per vocabulary bar chart (the metrics keep the
    ``LANGUAGE_TOP`` most frequent)."""

    metrics: str = "metrics.json"
    summary: str = "summary.json"
    timings: str = "timings.json"
    plots_dir: str = "report"
    preview: int = 16
    preview_seed: int = 0
    top_n: int = 20

    def __post_init__(self) -> None:
        for name in ("metrics", "summary", "timings"):
            path = getattr(self, name)
            require(bool(path) and not path.endswith("/"), name, f"must be a file path, got {path!r}")
        require(self.summary != self.metrics, "summary", "must differ from metrics")
        require(self.timings not in (self.metrics, self.summary), "timings", "must differ from metrics and summary")
        require(bool(self.plots_dir), "plots_dir", "must be a directory path")
        require(0 <= self.preview <= 256, "preview", f"must be in [0, 256], got {self.preview}")
        require(self.preview_seed >= 0, "preview_seed", f"must be >= 0, got {self.preview_seed}")
        require(1 <= self.top_n <= LANGUAGE_TOP, "top_n", f"must be in [1, {LANGUAGE_TOP}], got {self.top_n}")


def _quantiles(values: np.ndarray) -> dict[str, float]:
    if len(values) == 0:
        return {}
    q = np.quantile(values, [0.05, 0.25, 0.5, 0.75, 0.95])
    return {"p05": float(q[0]), "p25": float(q[1]), "median": float(q[2]), "p75": float(q[3]), "p95": float(q[4]),
            "mean": float(values.mean())}


WORD = re.compile(r"[^\W_]+(?:['-][^\W_]+)*")  # a word: letters/digits, inner apostrophes and hyphens
LENGTH_BINS = tuple(range(0, 101, 10))  # description words: [0, 10), [10, 20), ..., [90, 100), then >= 100


def words(text: str) -> int:
    """Words in a text ("a chef's knife, well-worn." has 4)."""
    return len(WORD.findall(text))


@dataclass
class LanguageCounts:
    """What :func:`language_stats` is made of, for a run of scene records: per-scene and per-object
    values in order, name counters and the vocabulary. Counts of consecutive chunks merge by
    concatenation (:meth:`merge`, in chunk order), so the report's tasks give the figures of one pass."""

    lengths: list = field(default_factory=list)
    n_objects: list = field(default_factory=list)
    n_parts: list = field(default_factory=list)
    ins_words: list = field(default_factory=list)
    objects: collections.Counter = field(default_factory=collections.Counter)
    parts: collections.Counter = field(default_factory=collections.Counter)
    levels: collections.Counter = field(default_factory=collections.Counter)
    vocabulary: set = field(default_factory=set)

    def add(self, scene: dict) -> None:
        self.lengths.append(words(scene["description"]))
        self.vocabulary.update(w.lower() for w in WORD.findall(scene["description"]))
        self.n_objects.append(len(scene["objects"]))
        for o in scene["objects"]:
            self.objects[o["name"]] += 1
            self.parts.update(o["parts"])
            self.n_parts.append(len(o["parts"]))
        for ins in scene["instructions"]:
            self.levels[ins["level"]] += 1
            self.ins_words.append(words(ins["text"]))

    def merge(self, other: LanguageCounts) -> LanguageCounts:
        for name in ("lengths", "n_objects", "n_parts", "ins_words"):
            getattr(self, name).extend(getattr(other, name))
        for name in ("objects", "parts", "levels"):
            getattr(self, name).update(getattr(other, name))
        self.vocabulary |= other.vocabulary
        return self

    def stats(self) -> dict:
        """The ``language`` section of metrics.json (:func:`language_stats`)."""
        if not self.lengths:
            return {"scenes": 0}
        lengths_a = np.asarray(self.lengths, dtype=np.float64)
        hist = np.histogram(np.minimum(lengths_a, LENGTH_BINS[-1]), bins=[*LENGTH_BINS, np.inf])[0]
        labels = [f"{a}-{b - 1}" for a, b in zip(LENGTH_BINS, LENGTH_BINS[1:])] + [f">={LENGTH_BINS[-1]}"]
        objects, parts, levels = self.objects, self.parts, self.levels
        return {
            "scenes": len(self.lengths),
            "description_words": {"min": int(lengths_a.min()), "max": int(lengths_a.max()), **_quantiles(lengths_a),
                                  "histogram": dict(zip(labels, (int(h) for h in hist)))},
            "vocabulary_words": len(self.vocabulary),
            "objects_per_scene": _quantiles(np.asarray(self.n_objects, dtype=np.float64)),
            "parts_per_object": _quantiles(np.asarray(self.n_parts, dtype=np.float64)),
            "object_names": {"distinct": len(objects), "mentions": sum(objects.values()),
                             "top": dict(sorted(objects.items(), key=lambda kv: (-kv[1], kv[0]))[:LANGUAGE_TOP])},
            "part_names": {"distinct": len(parts), "mentions": sum(parts.values()),
                           "top": dict(sorted(parts.items(), key=lambda kv: (-kv[1], kv[0]))[:LANGUAGE_TOP])},
            "instructions": {"object_level": levels.get("object", 0), "part_level": levels.get("part", 0),
                             "words": _quantiles(np.asarray(self.ins_words, dtype=np.float64))},
        }


def language_stats(scenes) -> dict:
    """Description lengths and object/part vocabulary of scene records (``description``, ``objects``,
    ``instructions``): the paper's Fig. 2b (words per description, 10-word bins) and Fig. 2c (objects and
    parts named, most frequent first)."""
    counts = LanguageCounts()
    for scene in scenes:
        counts.add(scene)
    return counts.stats()


@dataclass(frozen=True)
class Grasps:
    """Every grasp of the filter output, flattened: ``torque`` (G,) float64 T~, ``positive`` (G,) bool,
    ``reason`` (G,) object (the ``negative_reason``: None for a positive), ``keys`` (G, 3) int64
    (sample row, object_index, part_index) and ``positive_per_sample`` (S,) the ``n_positive`` column."""

    torque: np.ndarray
    positive: np.ndarray
    reason: np.ndarray
    keys: np.ndarray
    positive_per_sample: np.ndarray

    def per_group(self, level: str) -> tuple[np.ndarray, np.ndarray]:
        """Stored and positive grasps per ``"part"`` (id, object, part) or ``"object"`` (id, object), over
        the groups with at least one stored grasp (in key order); two (groups,) float64 arrays."""
        cols = {"part": slice(0, 3), "object": slice(0, 2)}[level]
        if len(self.torque) == 0:
            return np.zeros(0), np.zeros(0)
        keys = self.keys[:, cols]
        if keys.min() >= 0 and keys[:, 0].max() < 2**31 and keys[:, 1:].max(initial=0) < 2**16:
            # one int64 a grasp, in the same order as the rows (row, object, part): a 1-D sort, not a
            # row-wise one (which took 0.1 s per 30,000 grasps)
            packed = keys[:, 0] << 32
            for j in range(1, keys.shape[1]):
                packed |= keys[:, j] << (32 - 16 * j)
            _, inv = np.unique(packed, return_inverse=True)
        else:
            _, inv = np.unique(keys, axis=0, return_inverse=True)
        inv = inv.reshape(-1)
        return (np.bincount(inv).astype(np.float64),
                np.bincount(inv, weights=self.positive.astype(np.float64)))


    @classmethod
    def concat(cls, parts: list[Grasps]) -> Grasps:
        """The grasps of consecutive chunks (in chunk order): each part's sample rows count from 0, and
        come after those of the parts before it."""
        offset, keys = 0, []
        for g in parts:
            keys.append(g.keys + np.array([offset, 0, 0], np.int64))
            offset += len(g.positive_per_sample)
        return cls(
            torque=np.concatenate([g.torque for g in parts]).astype(np.float64) if parts else np.zeros(0),
            positive=np.concatenate([g.positive for g in parts]) if parts else np.zeros(0, bool),
            reason=np.concatenate([g.reason for g in parts]) if parts else np.zeros(0, object),
            keys=np.concatenate(keys) if keys else np.zeros((0, 3), np.int64),
            positive_per_sample=np.concatenate([g.positive_per_sample for g in parts]) if parts else np.zeros(0),
        )


def chunk_grasps(t) -> Grasps:
    """The grasps of one filter chunk (a table with ``grasps`` and ``n_positive``), rows counted from 0."""
    col = t.column("grasps").combine_chunks()
    flat = pc.list_flatten(col)
    torque = flat.field("torque").to_numpy(zero_copy_only=False)
    if "negative_reason" in [f.name for f in flat.type]:
        reason = np.array(flat.field("negative_reason").to_pylist(), dtype=object)
    else:  # output of a filter before cleaning: T~ alone decided
        reason = np.where(torque > 0, None, "torque").astype(object)
    parent = pc.list_parent_indices(col).to_numpy(zero_copy_only=False).astype(np.int64)
    keys = np.column_stack([parent, flat.field("object_index").to_numpy(zero_copy_only=False),
                            flat.field("part_index").to_numpy(zero_copy_only=False)]).astype(np.int64)
    return Grasps(torque=torque.astype(np.float64),
                  positive=flat.field("positive").to_numpy(zero_copy_only=False).astype(bool),
                  reason=reason, keys=keys.reshape(-1, 3), positive_per_sample=t.column("n_positive").to_numpy())


@dataclass
class ChunkFigures:
    """What the report reads of chunk ``k`` (:func:`chunk_figures`): every stage's manifest and the ids it
    rejected whole, the kept scenes' language counts and nearest F1, and the filter's grasps."""

    k: int
    manifests: dict
    rejected: dict
    language: LanguageCounts
    nearest: np.ndarray
    grasps: Grasps | None


def chunk_figures(data_dir: Path, k: int) -> ChunkFigures:
    data_dir = Path(data_dir)
    manifests, rejected = {}, {}
    for name in CHUNKED + ("shard",):
        store = ChunkStore(data_dir / name)
        manifest = store.manifest(k)
        if manifest is None:
            continue
        manifests[name] = manifest
        rej = store.read_rejects(k)
        rejected[name] = pc.filter(rej.column("id"), pc.is_null(rej.column("item"))).to_pylist()
    language, nearest = LanguageCounts(), np.zeros(0)
    dstore = ChunkStore(data_dir / "dedup")
    if dstore.manifest(k) is not None:
        d = dstore.read(k, ["description", "objects", "instructions", "nearest_score"])
        for scene in d.select(["description", "objects", "instructions"]).to_pylist():
            language.add(scene)
        col = d.column("nearest_score").to_numpy(zero_copy_only=False).astype(np.float64)
        nearest = col[~np.isnan(col)]
    fstore = ChunkStore(data_dir / "filter")
    grasps = chunk_grasps(fstore.read(k, ["grasps", "n_positive"])) if fstore.manifest(k) is not None else None
    return ChunkFigures(k, manifests, rejected, language, nearest, grasps)


def report_chunks(data_dir: Path) -> list[int]:
    """Every chunk index any stage of the run has written."""
    return sorted({k for name in CHUNKED + ("shard",) for k in ChunkStore(Path(data_dir) / name).chunks()})


def _grasp_metrics(grasps: Grasps) -> dict:
    """T~ and grasp statistics of the filter output (the ``torque`` section of metrics.json).

    ``positive`` / ``positive_fraction`` / ``positive_T`` / ``positive_per_sample`` describe the grasps
    flagged positive (T~ > 0, owned and collision-free; T~ > 0 alone with ``filter.clean: false``);
    ``torque_positive`` counts T~ > 0 alone. ``negative_reasons`` counts each ``negative_reason`` with its
    share of all grasps; ``cleaning`` says how many T~-positive grasps the ownership and jaw-collision
    checks removed and that share of the T~-positive grasps. ``grasps_per_part`` /
    ``positive_grasps_per_part`` are quantiles over the parts with at least one stored grasp (grasps
    grouped by (id, object_index, part_index)), ``positive_grasps_per_object`` over the objects with at
    least one stored grasp.
    """
    torque, positive, reason = grasps.torque, grasps.positive, grasps.reason
    per_sample_pos = grasps.positive_per_sample
    n = len(torque)
    pos = torque[positive]
    t_pos = int((torque > 0).sum())
    counts = {r: int((reason == r).sum()) for r in NEGATIVE_REASONS}

    def share(a: int, b: int) -> float:
        return float(a / b) if b else 0.0

    part_n, part_pos = grasps.per_group("part")
    _, obj_pos = grasps.per_group("object")
    removed = counts["not_owned"] + counts["jaw_collision"]
    return {
        "grasps": int(n),
        "positive": int(len(pos)),
        "positive_fraction": share(len(pos), n),
        "torque_positive": t_pos,
        "torque_positive_fraction": share(t_pos, n),
        "negative_minus_one_over_r": int((torque < 0).sum()),
        "zero": int((torque == 0).sum()),
        "positive_T": _quantiles(pos),
        "positive_per_sample": _quantiles(per_sample_pos.astype(np.float64)),
        "negative_reasons": {r: {"count": counts[r], "share": share(counts[r], n)} for r in NEGATIVE_REASONS},
        "cleaning": {
            "torque_positive": t_pos,
            "not_owned": counts["not_owned"],
            "not_owned_share": share(counts["not_owned"], t_pos),
            "jaw_collision": counts["jaw_collision"],
            "jaw_collision_share": share(counts["jaw_collision"], t_pos),
            "removed": removed,
            "removed_share": share(removed, t_pos),
        },
        "grasps_per_part": _quantiles(part_n),
        "positive_grasps_per_part": _quantiles(part_pos),
        "positive_grasps_per_object": _quantiles(obj_pos),
    }


def _grasp_eval(data_dir: Path) -> dict | None:
    """The evaluate stage's result (success rates per method), if it ran."""
    path = Path(data_dir) / "evaluate" / "grasp_eval.json"
    if not path.exists():
        return None
    result = json.loads(path.read_text())
    return {k: result[k] for k in ("protocol", "teacher_per_part", "objects", "methods", "by_teacher", "weights",
                                   "leaked_categories", "unchecked_nets", "min_category_objects", "ceiling_stream")
            if k in result}


def build_metrics(data_dir: Path, figures: list[ChunkFigures] | None = None) -> tuple[dict, Grasps]:
    """metrics.json from the stages' outputs under ``data_dir``, and the filter's grasps it was made
    from. ``figures``: :func:`chunk_figures` of every chunk (:func:`report_chunks`) already read (the
    stage reads them on its workers), else they are read here."""
    data_dir = Path(data_dir)
    if figures is None:
        figures = [chunk_figures(data_dir, k) for k in report_chunks(data_dir)]
    figures = sorted(figures, key=lambda f: f.k)
    stages, first_reject = {}, {}
    for name in CHUNKED + ("shard",):
        present = [f for f in figures if name in f.manifests]
        if not present:
            raise FileNotFoundError(f"report: stage '{name}' has no output in {data_dir / name}; run the pipeline first")
        entry = {"in": 0, "out": 0, "rejected": 0, "reasons": collections.Counter(), "item_reasons": collections.Counter()}
        for f in present:
            m = f.manifests[name]
            entry["in"] += m["n_in"]
            entry["out"] += m["n_out"]
            entry["rejected"] += m["n_rejected"]
            entry["reasons"].update(m["reasons"])
            entry["item_reasons"].update(m["item_reasons"])
            for sid in f.rejected[name]:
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

    grasps = Grasps.concat([f.grasps for f in figures if f.grasps is not None])
    grasp_stats = _grasp_metrics(grasps)
    nearest = np.concatenate([f.nearest for f in figures]) if figures else np.zeros(0)
    language = LanguageCounts()
    for f in figures:
        language.merge(f.language)
    # the categories of this run's objects (categories.json also lists the catalog's unseen ones, objects 0)
    cats = [c for c in json.loads((data_dir / "split" / "categories.json").read_text())["categories"] if c["objects"]]
    from pipeline.runner import sink_record

    shard_record = sink_record(data_dir, "shard")
    if shard_record is None:
        raise FileNotFoundError(f"report: no shards recorded in {data_dir / 'shard'}; run the shard stage first")
    scenes = stages["scenes"]["in"]
    rejected = sum(s["rejected"] for s in stages.values())
    metrics = {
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
        "language": language.stats(),
        "review": {reason: stages["ground"]["reasons"].get(reason, 0) + stages["ground"]["item_reasons"].get(reason, 0)
                   for reason in REVIEW_REASONS},  # what each automatic review rule removed (ground.review)
        "torque": grasp_stats,
        "grasp_eval": _grasp_eval(data_dir),
        "split": {
            "images": shard_record["counts"],
            "base_image_share": (shard_record["counts"].get("base", 0) / max(1, sum(shard_record["counts"].values()))),
            "categories": {"total": len(cats), "base": sum(c["side"] == "base" for c in cats),
                           "new": sum(c["side"] == "new" for c in cats)},
            "objects": {"base": sum(c["objects"] for c in cats if c["side"] == "base"),
                        "new": sum(c["objects"] for c in cats if c["side"] == "new")},
        },
    }
    return metrics, grasps


def headline(metrics: dict) -> dict:
    """The figures a person compares runs by, from :func:`build_metrics`' result: scenes in, in the shards
    and rejected; what dedup dropped; grasps, positives and their share; base/new images and categories;
    and base/new/H success of each evaluated method (the nets and the baselines; absent without the
    evaluate stage). Rates are rounded to 4 decimals, so a table of runs fits one screen."""
    acc, torque, split = metrics["accounting"], metrics["torque"], metrics["split"]
    out = {
        "scenes": {"in": acc["scenes"], "in_shards": acc["in_shards"], "rejected": acc["rejected"]},
        "dedup_dropped": metrics["dedup"]["dropped"],
        "grasps": {"total": torque["grasps"], "positive": torque["positive"],
                   "positive_share": round(torque["positive_fraction"], 4)},
        "images": {side: split["images"].get(side, 0) for side in ("base", "new")},
        "categories": {side: split["categories"][side] for side in ("base", "new")},
    }
    evaluation = metrics.get("grasp_eval")
    if evaluation:
        out["success"] = {name: {k: round(m[k], 4) for k in ("base", "new", "H") if m.get(k) is not None}
                          for name, m in sorted(evaluation["methods"].items())}
    return out


@dataclass(frozen=True)
class ReportTask:
    """Read what the report needs of chunks ``ks`` (:func:`chunk_figures`)."""

    ks: tuple[int, ...]

    def run(self, state: WorkerState) -> dict:
        return {"figures": [chunk_figures(state.data_dir, k) for k in self.ks]}


class ReportStage(SinkStage):
    """The chunks' figures are read on the executor, :data:`CHUNKS_PER_TASK` chunks a task; the metrics,
    plots and preview are made from them in the stage's process (sums, concatenations in chunk order and
    quantiles: linear in the grasps and scenes, with numpy)."""

    name = "report"
    sections_read = ("shard",)  # shard.out_dir: where the preview's samples come from
    sources = CHUNKED + ("shard", "evaluate")
    config_cls = ReportConfig
    spread_outputs = True
    code = ("stages/__init__.py", "stages/report.py", "stages/report_plots.py", "stages/filter", "dataset")

    def out_root(self, data_dir: Path, debug_dir: Path | None) -> Path:
        return Path(".")  # metrics, summary, timings and plots_dir are paths from the working directory

    def plan(self, ctx: SinkContext) -> list[ReportTask]:
        ks = report_chunks(ctx.data_dir)
        return [ReportTask(tuple(ks[i:i + CHUNKS_PER_TASK])) for i in range(0, len(ks), CHUNKS_PER_TASK)]

    def finish(self, ctx: SinkContext, records: list[dict]) -> dict:
        metrics, grasps = build_metrics(ctx.data_dir, [f for r in records for f in r["figures"]])
        write_json(metrics, Path(self.config.metrics))
        write_json(headline(metrics), Path(self.config.summary))
        logs = {p.stem: json.loads(p.read_text()) for p in sorted((ctx.data_dir / "_logs").glob("*.json"))}
        write_json(logs, Path(self.config.timings))  # not among the files: wall times are no output
        files = [self.config.metrics, self.config.summary] + self.write_report(metrics, grasps)
        n = metrics["accounting"]["scenes"]
        return {"files": files, "n_in": n, "n_out": n}

    def write_report(self, metrics: dict, grasps: Grasps) -> list[str]:
        """The plots and their tables, and ``preview.png`` (with ``preview.json``: the ids shown) from the
        shards in ``shard.out_dir``; without shards the preview is left out, saying so on stderr. Returns
        the files written."""
        from stages.report_plots import plot_tables, write_plots

        plots = Path(self.config.plots_dir)
        tables = plot_tables(metrics, grasps.torque, grasps.reason, grasps.per_group("part"),
                             grasps.per_group("object"), self.config.top_n)
        written = [str(p) for p in write_plots(tables, plots)]
        preview, listing = plots / "preview.png", plots / "preview.json"
        for stale in (preview, listing):
            stale.unlink(missing_ok=True)
        if self.config.preview == 0:
            return written
        from dataset.preview import write_preview

        shards = Path(self.sections["shard"].out_dir)
        try:
            ids = write_preview(shards, preview, self.config.preview, seed=self.config.preview_seed)
        except FileNotFoundError as exc:
            print(f"report: {exc}; {preview} not written", file=sys.stderr)
            return written
        write_json({"n": self.config.preview, "seed": self.config.preview_seed, "split": None, "ids": ids}, listing)
        return written + [str(preview), str(listing)]


STAGE = ReportStage
