"""Throughput of the ``openai`` scenes backend against the local chat-completions test server.

The server (tests/chat_server.py) runs in its own process and answers each request with a good template
scene after a fixed delay that stands in for the model's latency; the scenes stage runs end to end
(prompting, HTTP, the request cache, strict checking, Parquet chunks) in a fresh data folder per row.
Side by side in one run: the default concurrency (params.yaml, 8) and one request at a time.

    .venv/bin/python bench/bench_llm_openai.py [--scenes 256] [--delays 0 0.1]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def serve(delay: float, folder: Path) -> tuple[subprocess.Popen, str]:
    port_file = folder / f"port-{delay}"
    proc = subprocess.Popen([sys.executable, str(ROOT / "tests" / "chat_server.py"), str(port_file), str(delay)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while not port_file.exists() or not port_file.read_text():
        if time.time() > deadline or proc.poll() is not None:
            raise RuntimeError("the chat server did not start")
        time.sleep(0.05)
    return proc, f"http://127.0.0.1:{port_file.read_text()}/v1"


def run_once(url: str, scenes: int, concurrency: int | None, data: Path) -> tuple[float, int, int]:
    from pipeline.config import build
    from pipeline.runner import RunParams, run_stage
    from stages.scenes import ScenesConfig, ScenesStage

    openai = {"base_url": url, "model": "bench", "api_key_env": None}
    if concurrency is not None:
        openai["concurrency"] = concurrency
    cfg = build(ScenesConfig, {"backend": "openai", "num_scenes": scenes, "openai": openai}, "scenes")
    stage = ScenesStage(cfg, RunParams(seed=1, chunk_size=64))
    t0 = time.perf_counter()
    summary = run_stage(stage, data_dir=data, progress=False)
    return time.perf_counter() - t0, summary.n_out, summary.n_rejected


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=256)
    ap.add_argument("--delays", type=float, nargs="+", default=[0.0, 0.1], help="server latency per request, s")
    args = ap.parse_args()
    from stages.scenes import ScenesConfig

    default = ScenesConfig().openai.concurrency
    print(f"openai scenes backend vs tests/chat_server.py: {args.scenes} scenes, chunks of 64, "
          f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}")
    print(f"{'latency':>8s} {'concurrency':>11s} {'wall s':>7s} {'scenes/s':>9s} {'kept':>5s} {'rejected':>8s}")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for delay in args.delays:
            proc, url = serve(delay, tmp)
            try:
                rates = {}
                for conc in (default, 1):
                    wall, kept, rej = run_once(url, args.scenes, conc, tmp / f"d{delay}-c{conc}")
                    rates[conc] = args.scenes / wall
                    print(f"{delay * 1000:6.0f}ms {conc:11d} {wall:7.2f} {rates[conc]:9.1f} {kept:5d} {rej:8d}")
                print(f"{'':8s} {'ratio':>11s} {rates[default] / rates[1]:7.2f}x  (concurrency {default} / 1)")
            finally:
                proc.kill()
                proc.wait()


if __name__ == "__main__":
    main()
