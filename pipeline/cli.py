"""Command line: ``python -m pipeline <command>``.

    run <stage> [--limit N] [--ids ID,...] [--backend NAME]   run one stage (DVC calls this)
    export FORMAT --out DIR                                   shards -> grasp-anything | grasp-anything-pp | jacquard
    check                                                     validate every section of params.yaml
    stages                                                    list stages and their backends

A run with ``--limit`` or ``--ids`` is a debug run: it reads the previous stage's full output and writes
to ``data/_debug/<stage>/`` (or ``--out``), leaving the DVC-tracked outputs alone.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from pipeline.config import ConfigError, check_sections, load_params
from pipeline.runner import AccountingError, MissingInputError, Selection, make_stage, run_stage
from pipeline.store import write_json


def _threads() -> None:
    # Two threads under load ran 3-25x slower than one on the 2-core machines this is developed on.
    n = os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("TOKENIZERS_PARALLELISM", "false")
    try:
        import torch

        torch.set_num_threads(int(n))
    except ImportError:
        pass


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
    e = sub.add_parser("export", help="write the shards in a training repository's layout")
    e.add_argument("format", choices=("grasp-anything", "grasp-anything-pp", "jacquard"))
    e.add_argument("--out", required=True, help="output directory")
    e.add_argument("--shards", default=None, help="shard directory (default: shard.out_dir from params)")
    e.add_argument("--split", nargs="+", default=["base", "new"], choices=["base", "new"])
    sub.add_parser("check", help="validate params.yaml")
    sub.add_parser("stages", help="list stages and backends")
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    from stages import ORDER, get_stage

    try:
        params = load_params(args.params)
        check_sections(params, ORDER, source=args.params)
        if args.command == "check":
            for name in ORDER:
                make_stage(get_stage(name), params, source=args.params)
            print(f"{args.params}: ok")
            return 0
        if args.command == "export":
            from pipeline.export import export

            shards = Path(args.shards or (params.get("shard") or {}).get("out_dir", "shards"))
            if not any(shards.glob("*-of-*.parquet")):
                print(f"error: no shards in {shards} (run the pipeline first: make repro)", file=sys.stderr)
                return 1
            counts = export(shards, Path(args.out), args.format, args.split)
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
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    _threads()
    selection = Selection(args.limit, frozenset(args.ids.split(",")) if args.ids else None)
    try:
        if getattr(stage, "sink", False):
            summary = stage.run_sink(Path(args.data), Path(args.out) if args.out else None, selection,
                                     progress=not args.no_progress)
            if not selection.active:
                write_json({"stage": stage.name, "seconds": round(summary.seconds, 3), "computed_in": summary.computed_in},
                           Path(args.data) / "_logs" / f"{stage.name}.json")
        else:
            summary = run_stage(stage, Path(args.data), Path(args.out) if args.out else None, selection,
                                progress=not args.no_progress, log=lambda m: print(m, file=sys.stderr))
    except (MissingInputError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except AccountingError as exc:
        print(f"accounting error (a bug in the stage): {exc}", file=sys.stderr)
        return 3
    print(summary.line())
    return 0
