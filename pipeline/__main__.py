import sys

try:
    from pipeline.cli import main
except ModuleNotFoundError as exc:  # dvc repro started outside the project's environment
    print(f"error: {exc} — this Python ({sys.executable}) is not the project's environment.\n"
          "Run the DAG with `make repro` (it creates .venv and puts it first on PATH), or activate it first:\n"
          "  source .venv/bin/activate && dvc repro", file=sys.stderr)
    raise SystemExit(2) from None

raise SystemExit(main())
