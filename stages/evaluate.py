"""Stage evaluate: base-to-new grasp success of the configured nets and baselines on the shards.

Scores with :mod:`stages.grasp.evaluation` (target given, teacher grasps from the true masks) on the
shards the shard stage wrote, for each weights file in ``evaluate.weights`` (run with the grasp stage's
``grasp.net`` decode and jaw settings), each net also as the pipeline labels with it (``<net>+filter``: its
peaks on every part, then the filter stage's T~ and cleaning, the best-T~ positive an object) and, with
``evaluate.baselines``, the minimum-area-rectangle and antipodal baselines, the pipeline's labeller and the
ceiling (a second teacher draw). The teacher uses
the ``grasp.antipodal`` and ``filter`` sections, as the grasp and filter stages do. A net's new figure
is over the categories its weights say it never trained on; the stage warns (and the result lists,
``leaked_categories``) when new-side categories are among them. Per-category figures need
``evaluate.min_category_objects`` objects. The result goes to
``<data>/evaluate/grasp_eval.json``; the report stage copies it into ``metrics.json``. The same result is
printed by ``python -m pipeline eval-grasps``, which takes any weights on any shards.

The stage scores the first ``evaluate.max_images`` images of each split (2,000 by default), so its cost
stops growing with the run: it took 0.11-0.15 s an image on one core (`bench/bench_scale.py`,
`bench/bench_sinks.py`) before the labeller and ceiling rows, which add about half of that (a teacher
draw each a density), so 0.17-0.23 s: 50-65 hours for a million images and 11-15 core-minutes for the
capped 4,000, spread over the executor a row group (64 images) a task, so about 15 s on 64 workers. At
about three objects an image, 2,000 images put the standard error of a success rate near 0.8,
sqrt(p (1 - p) / n), below 0.01.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path

from pipeline.chunk import WorkerState
from pipeline.config import require
from pipeline.stage import MissingInputError, SinkContext, SinkStage
from pipeline.store import write_json

RESULT = "grasp_eval.json"


@dataclass(frozen=True)
class EvaluateConfig:
    shards: str = "shards"  # the shard stage's out_dir
    weights: tuple[str, ...] = ("models/graspnet/graspnet.safetensors",)
    baselines: bool = True
    teacher_per_part: tuple[int, ...] = (16, 6)  # teacher densities; the first is the headline
    max_images: int | None = 2000  # per split, the first in shard order; None = all
    min_category_objects: int = 30  # per-category figures only for categories with this many objects

    def __post_init__(self) -> None:
        require(self.min_category_objects >= 1, "min_category_objects",
                f"must be >= 1, got {self.min_category_objects}")
        require(self.max_images is None or self.max_images >= 1, "max_images",
                f"must be >= 1 (or null for all), got {self.max_images}")
        require(len(set(self.weights)) == len(self.weights), "weights", "lists a file twice")
        require(len(self.teacher_per_part) >= 1 and all(1 <= d <= 1000 for d in self.teacher_per_part),
                "teacher_per_part", "needs one or more values in [1, 1000]")


PROTOCOL = ("target given: one grasp per (image, object), success iff IoU > 0.25 and angle difference < 30 deg "
            "with a teacher grasp (cleaned T~-positive antipodal grasps on the true masks, teacher_per_part "
            "candidates per part); base/new by the object's LVIS category, a net's new over the categories it "
            "never trained on; 95% intervals (Wilson; H by the delta method); ceiling = a second teacher draw")


def _weights(weights) -> list[Path]:
    from stages.grasp import weights_path

    paths = [weights_path(w) for w in weights]
    missing = [str(p) for p in paths if not p.exists()]
    if missing:
        raise FileNotFoundError(f"evaluate: weights not found: {', '.join(missing)}")
    return paths


def run_evaluation(shards: Path, weights, seed: int, grasp_config, filter_config, baselines: bool = True,
                   limit: int | None = None, splits=("base", "new"), progress: bool = True,
                   teacher_per_part=(16, 6), max_images: int | None = None,
                   min_category_objects: int = 30) -> dict:
    """Load the methods and score them on the shards in this process (``eval-grasps``; the stage spreads
    the same rows over its workers): the first ``max_images`` images of each split (None: all), then the
    first ``limit`` of those."""
    from itertools import chain, islice

    from pipeline.runner import progress_bar
    from dataset.shards import shard_rows
    from stages.grasp.evaluation import evaluate, load_methods, net_categories

    paths = _weights(weights)
    methods = load_methods(paths, grasp_config, seed, baselines, filter_config)
    rows = chain.from_iterable(islice(shard_rows(Path(shards), [s]), max_images) for s in splits)
    if limit is not None:
        rows = islice(rows, limit)
    bar = progress_bar(limit, "evaluate", enabled=progress)
    result = evaluate(rows, methods, seed, grasp_config.antipodal, filter_config, teacher_per_part,
                      progress=bar.update, train_categories=net_categories(paths),
                      min_category_objects=min_category_objects)
    bar.close()
    return {**result, "weights": {p.stem: str(w) for p, w in zip(paths, weights)}, "protocol": PROTOCOL}


def row_slices(shards: Path, max_images: int | None, limit: int | None = None,
               splits=("base", "new")) -> list[tuple[str, int, int]]:
    """The rows :func:`run_evaluation` scores, as (shard file, row group, rows of it taken from its start),
    in shard order: the first ``max_images`` of each split, then the first ``limit`` of those. Read from
    the files' footers (each file's schema version checked)."""
    import pyarrow.parquet as pq

    from dataset.shards import shard_files

    out, left = [], limit
    for split in splits:
        cap = max_images
        for f in shard_files(Path(shards), [split]):
            meta = pq.ParquetFile(f).metadata
            for g in range(meta.num_row_groups):
                take = min(x for x in (meta.row_group(g).num_rows, cap, left) if x is not None)
                if take <= 0:
                    break
                out.append((str(f), g, take))
                cap = None if cap is None else cap - take
                left = None if left is None else left - take
    return out


@dataclass(frozen=True)
class EvaluateTask:
    """Tally the methods on the first ``rows`` rows of row group ``group`` of shard file ``path``."""

    path: str
    group: int
    rows: int

    def run(self, state: WorkerState) -> dict:
        import pyarrow.parquet as pq

        from stages.grasp.evaluation import tally

        stage = state.stage
        stage.ensure_setup()
        rows = pq.ParquetFile(self.path).read_row_group(self.group).slice(0, self.rows).to_pylist()
        tallies = tally(rows, stage.methods, stage.run.seed, stage.sections["grasp"].antipodal,
                        stage.sections["filter"], stage.config.teacher_per_part)
        return {"slice": (self.path, self.group), "tallies": tallies}


class EvaluateStage(SinkStage):
    """Spread over the executor one task per shard row group (64 rows by default) of the scored rows;
    each worker loads the methods once (:meth:`setup`); the integer tallies merge in the stage's process."""

    name = "evaluate"
    globals_read = ("seed",)
    sections_read = ("grasp", "filter")
    sources = ("shard",)
    config_cls = EvaluateConfig
    spread_outputs = True
    code = ("stages/__init__.py", "stages/evaluate.py", "dataset", "stages/grasp", "graspnet", "stages/filter",
            "stages/render")

    @property
    def uses_model(self) -> bool:
        return True  # the nets: torch imported before the pool forks, actors on Ray

    def out_root(self, data_dir: Path, debug_dir: Path | None) -> Path:
        return (debug_dir if debug_dir is not None else Path(data_dir)) / self.name

    def extra_inputs(self, data_dir: Path) -> dict:
        from stages.grasp import file_digest, weights_path

        return {w: file_digest(weights_path(w)) if weights_path(w).exists() else None for w in self.config.weights}

    def setup(self) -> None:
        from stages.grasp.evaluation import load_methods

        self.methods = load_methods(_weights(self.config.weights), self.sections["grasp"], self.run.seed,
                                    self.config.baselines, self.sections["filter"])

    def plan(self, ctx: SinkContext) -> list[EvaluateTask]:
        from pipeline.runner import sink_record

        if sink_record(ctx.data_dir, "shard") is None:
            raise MissingInputError(f"evaluate: no shards recorded in {ctx.data_dir / 'shard'} — run the 'shard' stage first")
        _weights(self.config.weights)  # missing weights: refused before any task
        return [EvaluateTask(*s) for s in row_slices(Path(self.config.shards), self.config.max_images, ctx.selection.limit)]

    def finish(self, ctx: SinkContext, records: list[dict]) -> dict:
        from stages.grasp.evaluation import (Tallies, densities_of, leak_warnings, method_names, net_categories,
                                             summarize)

        c = self.config
        paths = _weights(c.weights)
        merged = Tallies.empty(densities_of(self.sections["grasp"].antipodal, c.teacher_per_part),
                               method_names(paths, c.baselines, filtered=True))  # load_methods' names
        for r in records:
            merged.merge(r["tallies"])
        result = {**summarize(merged, net_categories(paths), c.min_category_objects),
                  "weights": {p.stem: str(w) for p, w in zip(paths, c.weights)}, "protocol": PROTOCOL}
        for line in leak_warnings(result):
            ctx.log(f"evaluate: {line}")
        write_json({"config": asdict(c), **result}, Path(ctx.out) / RESULT)
        rows = result["objects"]["rows"]
        return {"files": [RESULT], "n_in": rows, "n_out": rows}


STAGE = EvaluateStage
