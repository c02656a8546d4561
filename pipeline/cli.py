"""Command line: ``python -m pipeline <command>``.

    run <stage> [--limit N] [--ids ID,...] [--backend NAME]   run one stage (DVC calls this)
    export FORMAT --out DIR                                   shards -> grasp-anything | grasp-anything-pp | jacquard
    check                                                     validate every section of params.yaml
    stages                                                    list stages and their backends
    convert-weights IN OUT [--trust-pickle] [--spec JSON]     grasp-net checkpoint -> safetensors with its NetSpec
    train-grasp [--shards DIR] [--out FILE] [--steps N]       train the grasp net on the base split (train_grasp)
    eval-grasps [--weights FILE ...] [--shards DIR]           base / new / H success with intervals, target given,
                                                              + baselines, the labeller and the ceiling
    preview --out FILE [--n N] [--shards DIR] [--split S]     contact sheet of N seeded shard samples (PNG)

A run with ``--limit`` or ``--ids`` is a debug run: it reads the previous stage's full output and writes
to ``data/_debug/<stage>/`` (or ``--out``), leaving the DVC-tracked outputs alone.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from pipeline.config import ConfigError, check_sections, load_params, section
from pipeline.runner import AccountingError, MissingInputError, Selection, make_stage, run_stage
from pipeline.store import write_json
from schemas import SchemaVersionError


def _threads() -> None:
    """One thread a process unless the caller says otherwise: two threads under load ran 3-25x slower than
    one on the 2-core machines this is developed on. torch reads ``OMP_NUM_THREADS`` when it is first
    imported (a model stage's setup, or its preload before a fork), so it is not imported here: a stage
    without a model does not pay the seconds of its import. Where it is imported already, it is told."""
    n = os.environ.setdefault("OMP_NUM_THREADS", "1")
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(int(n))


def _cross_check(configs: dict, source: str) -> None:
    """Fail before any work when the stages' settings cannot work together (pipeline/checks.py)."""
    from pipeline.checks import cross_checks

    problems = cross_checks(configs, root=Path(__file__).resolve().parents[1])
    if problems:
        raise ConfigError(f"{source}: this configuration cannot work:\n" + "\n".join(f"  {p}" for p in problems))


def _parser() -> argparse.ArgumentParser:
    from stages import ORDER

    p = argparse.ArgumentParser(prog="python -m pipeline", description="Grasp-dataset synthesis pipeline")
    p.add_argument("--params", default="params.yaml", help="params file (default: params.yaml)")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run one stage on the previous stage's output")
    r.add_argument("stage", choices=ORDER)
    r.add_argument("--limit", type=int, help="only the first N input samples (debug run)")
    r.add_argument("--ids", help="only these sample ids, comma-separated (debug run)")
    r.add_argument("--backend", help="override <stage>.backend")
    r.add_argument("--data", default="data", help="data directory (default: data)")
    r.add_argument("--out", help="output directory (default: data/<stage>, or data/_debug/<stage> for debug runs)")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    r.add_argument("--executor", choices=("local", "ray"), help="override executor.backend")
    r.add_argument("--workers", type=int, help="override executor.workers (0 = every core, 1 = no pool)")
    r.add_argument("--wait", action="store_true",
                   help="if another run is using the data directory, wait for it (default: stop with a message)")
    e = sub.add_parser("export", help="write the shards in a training repository's layout")
    e.add_argument("format", choices=("grasp-anything", "grasp-anything-pp", "jacquard"))
    e.add_argument("--out", required=True, help="output directory")
    e.add_argument("--shards", default=None, help="shard directory (default: shard.out_dir from params)")
    e.add_argument("--split", nargs="+", default=["base", "new"], choices=["base", "new"])
    sub.add_parser("check", help="validate params.yaml")
    sub.add_parser("stages", help="list stages and backends")
    w = sub.add_parser("convert-weights", help="grasp-net weights -> safetensors with their NetSpec (what the grasp stage reads)")
    w.add_argument("src", metavar="IN", help="pickled GR-ConvNet module, torch state dict or safetensors file")
    w.add_argument("dst", metavar="OUT", help="safetensors file to write")
    w.add_argument("--trust-pickle", action="store_true",
                   help="allow unpickling a whole-module checkpoint (restricted to the GR-ConvNet release's globals)")
    w.add_argument("--spec", help="NetSpec fields as a JSON object (needed for a bare state dict), "
                                  "e.g. '{\"arch\": \"ggcnn\", \"inputs\": [\"depth\"], \"input_size\": 300}'")
    t = sub.add_parser("train-grasp", help="train the grasp net on the base split of the shards (params: train_grasp)")
    t.add_argument("--shards", help="shard directory (default: train_grasp.shards)")
    t.add_argument("--out", help="weights file to write (default: train_grasp.out)")
    t.add_argument("--steps", type=int, help="training steps (default: train_grasp.steps)")
    t.add_argument("--no-progress", action="store_true", help="no progress bar")
    v = sub.add_parser("eval-grasps", help="score nets and baselines base-to-new with the target given")
    v.add_argument("--weights", nargs="*", help="safetensors files (default: evaluate.weights); none: baselines only")
    v.add_argument("--shards", help="shard directory (default: evaluate.shards)")
    v.add_argument("--split", nargs="+", default=["base", "new"], choices=["base", "new"])
    v.add_argument("--limit", type=int, help="only the first N images")
    v.add_argument("--max-images", type=int, help="only the first N images of each split (default: all)")
    v.add_argument("--no-baselines", action="store_true",
                   help="skip min_area_rect, antipodal, the labeller and the ceiling")
    v.add_argument("--min-category-objects", type=int,
                   help="per-category figures only from this many objects (default: evaluate.min_category_objects)")
    v.add_argument("--teacher-per-part", type=int, nargs="+",
                   help="teacher densities, the first the headline (default: evaluate.teacher_per_part)")
    v.add_argument("--json", help="also write the result to this JSON file")
    v.add_argument("--no-progress", action="store_true", help="no progress bar")
    pv = sub.add_parser("preview", help="draw seeded shard samples (masks, positive grasps, instructions) as a PNG grid")
    pv.add_argument("--n", type=int, default=16, help="samples (default: 16)")
    pv.add_argument("--out", required=True, help="PNG file to write")
    pv.add_argument("--shards", help="shard directory (default: shard.out_dir from params)")
    pv.add_argument("--split", choices=["base", "new"], help="only this split (default: both)")
    pv.add_argument("--seed", type=int, default=0, help="seed of the sample choice (default: 0)")
    return p


def _executor(params: dict, args: argparse.Namespace | None = None, source: str = "params"):
    """``executor:`` of the params with the command line's overrides (pipeline/executors.py)."""
    from pipeline.executors import build_executor_params

    data = section(params, "executor", getattr(args, "params", source))
    if args is not None and getattr(args, "executor", None):
        data["backend"] = args.executor
    if args is not None and getattr(args, "workers", None) is not None:
        data["workers"] = args.workers
    return build_executor_params(data, getattr(args, "params", source))


def _known_failure(exc: BaseException) -> str | None:
    """A one-line message for a failure whose cause is outside the code (a full disk, a damaged chunk, an
    LLM server that stopped answering, a GPU out of memory, a checkpoint that does not fit its net), with
    where it happened; None for anything else (a bug: the traceback is wanted)."""
    from pipeline.store import ChunkReadError, StoreWriteError

    known: list[type] = [StoreWriteError, ChunkReadError]
    for module, name in (("stages.scenes.openai_chat", "LLMUnavailable"), ("graspnet.weights", "WeightsError"),
                         ("torch", "OutOfMemoryError")):
        cls = getattr(sys.modules.get(module), name, None)
        if cls is not None:
            known.append(cls)
    if not isinstance(exc, tuple(known)):
        return None
    where = "; ".join(getattr(exc, "__notes__", []))
    hint = " (a smaller batch_size of that stage's backend may fit)" if type(exc).__name__ == "OutOfMemoryError" else ""
    return f"{type(exc).__name__}: {exc}{hint}" + (f" [{where}]" if where else "")


def _section(params: dict, name: str, cls, source: str, overrides: dict | None = None):
    from pipeline.config import build

    data = section(params, name, source)
    data.update({k: v for k, v in (overrides or {}).items() if v is not None})
    return build(cls, data, name, source)


def _shard_dir(params: dict, source: str) -> str:
    """``shard.out_dir``, read through the shard stage's config so a bad value fails naming the key."""
    from stages import get_stage

    return make_stage(get_stage("shard"), params, source=source).config.out_dir


def _train_grasp(args: argparse.Namespace, params: dict) -> int:
    from stages import get_stage
    from graspnet.predict import JawRule
    from stages.grasp.train import TrainConfig, train

    run = make_stage(get_stage("grasp"), params, source=args.params)
    filt = make_stage(get_stage("filter"), params, source=args.params).config
    config = _section(params, "train_grasp", TrainConfig, args.params,
                      {"shards": args.shards, "out": args.out, "steps": args.steps})
    a = run.config.antipodal
    _threads()
    try:
        record = train(config, run.run.seed, a, filt, JawRule(a.jaw_ratio, a.min_jaw, a.max_jaw),
                       progress=not args.no_progress)
    except (FileNotFoundError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    last = record["history"][-1] if record["history"] else {}
    print(f"train-grasp: {record['steps']} steps, {record['wall_seconds']:.0f} s, peak {record['peak_rss_mb']:.0f} MB, "
          f"val success {last.get('val_success')} -> {config.out}")
    return 0


def _eval_grasps(args: argparse.Namespace, params: dict) -> int:
    from stages import get_stage
    from stages.evaluate import run_evaluation
    from stages.grasp.eval_table import format_table
    from stages.grasp.evaluation import leak_warnings

    stage = make_stage(get_stage("evaluate"), params, source=args.params)
    weights = stage.config.weights if args.weights is None else args.weights
    shards = Path(args.shards or stage.config.shards)
    if args.limit is not None and args.limit < 1:
        raise ConfigError(f"--limit must be >= 1, got {args.limit}")
    if args.max_images is not None and args.max_images < 1:
        raise ConfigError(f"--max-images must be >= 1, got {args.max_images}")
    min_objects = stage.config.min_category_objects if args.min_category_objects is None else args.min_category_objects
    if min_objects < 1:
        raise ConfigError(f"--min-category-objects must be >= 1, got {min_objects}")
    _threads()
    try:
        result = run_evaluation(shards, weights, stage.run.seed, stage.sections["grasp"], stage.sections["filter"],
                                baselines=not args.no_baselines, limit=args.limit, splits=args.split,
                                progress=not args.no_progress,
                                teacher_per_part=args.teacher_per_part or stage.config.teacher_per_part,
                                max_images=args.max_images, min_category_objects=min_objects)
    except (FileNotFoundError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if args.json:
        write_json(result, Path(args.json))
    print(format_table(result))
    for line in leak_warnings(result):
        print(line, file=sys.stderr)
    return 0


def _preview(args: argparse.Namespace, params: dict) -> int:
    from dataset.preview import write_preview

    if args.n < 1:
        raise ConfigError(f"--n must be >= 1, got {args.n}")
    shards = Path(args.shards or _shard_dir(params, args.params))
    try:
        ids = write_preview(shards, Path(args.out), args.n, split=args.split, seed=args.seed)
    except (FileNotFoundError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(f"preview: {len(ids)} samples of {shards} -> {args.out}")
    return 0


def _convert_weights(args: argparse.Namespace) -> int:
    from graspnet.weights import WeightsError, convert_weights, spec_from_json

    try:
        spec = spec_from_json(args.spec) if args.spec else None
        done = convert_weights(args.src, args.dst, spec, trust_pickle=args.trust_pickle)
    except (WeightsError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(f"convert-weights: {done.n_tensors} tensors from {done.source} {args.src} -> {done.path}; "
          f"spec {done.spec.to_metadata()['graspgen.netspec']}")
    return 0


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    os.environ.setdefault("HF_HUB_OFFLINE", "1")  # runs are offline: a hub model is fetched first (make fetch)
    os.environ.setdefault("TOKENIZERS_PARALLELISM", "false")
    if args.command == "convert-weights":  # needs no params.yaml
        _threads()
        return _convert_weights(args)
    from stages import ORDER, PARAM_SECTIONS, get_stage

    try:
        params = load_params(args.params)
        check_sections(params, PARAM_SECTIONS, source=args.params)
        if args.command == "check":
            from stages.grasp.train import TrainConfig

            _cross_check({name: make_stage(get_stage(name), params, source=args.params).config for name in ORDER},
                         args.params)
            _section(params, "train_grasp", TrainConfig, args.params)
            _executor(params, None, args.params)
            print(f"{args.params}: ok")
            return 0
        if args.command == "train-grasp":
            return _train_grasp(args, params)
        if args.command == "eval-grasps":
            return _eval_grasps(args, params)
        if args.command == "preview":
            return _preview(args, params)
        if args.command == "export":
            from dataset.export import export

            shards = Path(args.shards or _shard_dir(params, args.params))
            from dataset.shards import shard_files

            try:
                if not shard_files(shards):
                    print(f"error: no shards in {shards} (run the pipeline first: make repro)", file=sys.stderr)
                    return 1
                counts = export(shards, Path(args.out), args.format, args.split)
            except SchemaVersionError as exc:
                print(f"error: {exc}", file=sys.stderr)
                return 1
            print(f"export {args.format}: " + ", ".join(f"{n} {k}" for k, n in sorted(counts.items())) + f" -> {args.out}")
            return 0
        if args.command == "stages":
            for name in ORDER:
                cls = get_stage(name)
                backends = ", ".join(cls.backends.names()) if cls.backends else "-"
                print(f"{name:8s} in: {cls.upstream or '-':7s} backends: {backends}")
            return 0
        if args.limit is not None and args.limit < 1:
            raise ConfigError(f"--limit must be >= 1, got {args.limit}")
        stage = make_stage(get_stage(args.stage), params, backend=args.backend, source=args.params)
        executor = _executor(params, args)
        configs = {name: (stage.config if name == args.stage else make_stage(get_stage(name), params, source=args.params).config)
                   for name in ORDER}
        _cross_check(configs, args.params)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    _threads()
    selection = Selection(args.limit, frozenset(args.ids.split(",")) if args.ids else None)
    from pipeline.locks import WorkspaceBusy, workspace_lock

    try:
        with workspace_lock(Path(args.data), f"python -m pipeline run {args.stage}", wait=args.wait):
            summary = run_stage(stage, Path(args.data), Path(args.out) if args.out else None, selection,
                                progress=not args.no_progress, log=lambda m: print(m, file=sys.stderr),
                                executor=executor)
    except WorkspaceBusy as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 4
    except (MissingInputError, FileNotFoundError, SchemaVersionError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except AccountingError as exc:
        print(f"accounting error (a bug in the stage): {exc}", file=sys.stderr)
        return 3
    except Exception as exc:  # failures with a clear cause get one line, not a traceback; bugs still raise
        message = _known_failure(exc)
        if message is None:
            raise
        print(f"error: {message}", file=sys.stderr)
        return 1
    print(summary.line())
    return 0
