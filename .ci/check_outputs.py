"""After ``dvc repro`` on this machine: fail when an output hash differs from the committed dvc.lock.

The lock records the hash of every stage's outputs as the machine that committed it computed them. A
fresh clone that recomputes the DAG must get the same bytes on any x86-64 CPU (domain/numerics.py pins
the kernels the numerical libraries choose); this names each output that moved, by stage, and
``summary.json`` when its headline figures differ. Run by ``make repro-check`` (CI runs it).
"""

import subprocess
import sys

import yaml


def outs(lock: dict) -> dict[tuple[str, str], str]:
    return {(stage, o["path"]): o.get("md5") or o.get("hash", "") for stage, entry in lock.get("stages", {}).items()
            for o in entry.get("outs", [])}


def main() -> int:
    committed = yaml.safe_load(subprocess.run(["git", "show", "HEAD:dvc.lock"], capture_output=True, text=True,
                                              check=True).stdout)
    with open("dvc.lock") as f:
        now = yaml.safe_load(f)
    old, new = outs(committed), outs(now)
    moved = [f"{stage}: {path} {old.get((stage, path), 'absent')} -> {new.get((stage, path), 'absent')}"
             for stage, path in sorted(set(old) | set(new)) if old.get((stage, path)) != new.get((stage, path))]
    summary = subprocess.run(["git", "diff", "--", "summary.json"], capture_output=True, text=True).stdout
    if summary:
        moved.append(f"summary.json (the headline figures):\n{summary}")
    if moved:
        print("the recomputed outputs differ from the committed dvc.lock (this machine's bytes are not the "
              "committed run's):", *moved, sep="\n  ", file=sys.stderr)
        return 1
    print(f"dvc repro on this machine: all {len(new)} outputs have the committed hashes")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
