"""Fail when the committed dvc.lock does not match the committed code and params.

On a clean clone nothing has run, so every stage's outputs (and the data deps they hand on) are missing:
that is expected. What must not appear is a code dep, a model file or a params section that differs from
what dvc.lock recorded: then `dvc repro` would rerun stages on a fresh machine, and the lock is stale.
Refresh it with `make repro` and commit dvc.lock together with the change.
"""

import json
import subprocess
import sys

PRODUCED = ("data/", "shards")  # outputs of other stages: absent on a clean clone


def main() -> int:
    r = subprocess.run(["dvc", "status", "--json"], capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout + r.stderr, file=sys.stderr)
        return r.returncode
    stale = []
    for stage, changes in json.loads(r.stdout or "{}").items():
        for change in changes:
            if not isinstance(change, dict):
                stale.append(f"{stage}: {change}")
                continue
            for path, status in change.get("changed deps", {}).items():
                if isinstance(status, dict):  # a params file: {section: "modified" | "new" | "deleted"}
                    stale += [f"{stage}: params {path}:{key} {s}" for key, s in status.items()]
                elif not path.startswith(PRODUCED):
                    stale.append(f"{stage}: dep {path} {status}")
    if stale:
        print("dvc.lock does not match the committed code and params (refresh: make repro, commit dvc.lock):",
              *stale, sep="\n  ", file=sys.stderr)
        return 1
    print("dvc.lock matches the code and params")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
