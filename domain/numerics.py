"""The same float bits on every x86-64 machine: what the numerical libraries may choose at run time, fixed
in one place before any of them is imported.

torch, its oneDNN and MKL, numpy and its OpenBLAS, and OpenCV each pick kernels for the CPU they find:
AVX-512 or AMX where there is one, AVX2 elsewhere. The kernels sum in different orders, so a matmul, a
convolution or a cosine differs in its last bits from one CPU to the next, and where a decision hangs on
such a value (a grasp peak, a BERTScore against its threshold) the labels change: a run on an AVX2 machine
wrote 14,647 grasps where the same params on an AVX-512 one wrote 14,644. :func:`pin` caps every library
at the AVX2 instruction set (x86-64-v3: every x86-64 server CPU since 2013, every AMD Zen), asks MKL for
its conditional numerical reproducibility at that level and fixes the thread counts, so a machine with
more runs the same kernels as one with AVX2. `bench/bench_isa.py` runs the model stages under two caps
and compares their bytes and decisions (a lower cap gives other bits, so the libraries obey the caps).

``domain`` (so every stage's process and worker) calls :func:`pin` when it is first imported; variables
already set are left as they are (a run that overrides one is not the project's bytes, and
:func:`effective` says so); ``GRASPGEN_NUMERICS=natural`` sets none. Ray workers get the same variables from :func:`worker_env`.
"""

from __future__ import annotations

import os

OFF = "GRASPGEN_NUMERICS"  # set to "natural" to leave every library its own choice (bench/bench_isa.py)
ISA = "AVX2"  # the cap; raise it only together with every committed dvc.lock output hash

PINNED: dict[str, str] = {
    "OMP_NUM_THREADS": "1",  # one thread a process: the project's parallelism is processes
    "MKL_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "ATEN_CPU_CAPABILITY": ISA.lower(),  # torch's own vectorised kernels (layer norm, softmax, gelu, ...)
    "ONEDNN_MAX_CPU_ISA": ISA,  # torch's convolutions and some of its matmuls
    "MKL_CBWR": ISA,  # MKL's matmuls: the AVX2 code path and its summation order on any CPU that has it
    "MKL_ENABLE_INSTRUCTIONS": ISA,
    "OPENBLAS_CORETYPE": "Haswell",  # numpy's and scipy's BLAS: its AVX2 kernels
    "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR",  # numpy's AVX-512 loops (exp, sin, cos, ...)
}

# OpenCV's AVX-512 and VNNI dispatch groups, and the /proc/cpuinfo flags each needs. OpenCV warns about
# disabling a feature the CPU lacks, so only those present are named.
_OPENCV_GROUPS = {
    "AVX512F": ("avx512f",),
    "AVX512-SKX": ("avx512f", "avx512cd", "avx512bw", "avx512dq", "avx512vl"),
    "AVX512-CLX": ("avx512f", "avx512cd", "avx512bw", "avx512dq", "avx512vl", "avx512_vnni"),
    "AVX512-ICL": ("avx512f", "avx512cd", "avx512bw", "avx512dq", "avx512vl", "avx512_vnni", "avx512vbmi",
                   "avx512vbmi2", "avx512_bitalg", "avx512_vpopcntdq", "avx512ifma"),
    "AVX_VNNI": ("avx_vnni",),
}


def cpu_flags() -> frozenset[str]:
    """The CPU's feature flags as Linux lists them (empty elsewhere)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    return frozenset(line.split(":", 1)[1].split())
    except OSError:
        pass
    return frozenset()


def opencv_disable(flags: frozenset[str]) -> str:
    """``OPENCV_CPU_DISABLE`` for a CPU with ``flags``: its OpenCV dispatch groups above AVX2."""
    return ",".join(name for name, need in _OPENCV_GROUPS.items() if all(f in flags for f in need))


def wanted() -> dict[str, str]:
    """Every variable :func:`pin` sets on this machine, and its value."""
    env = dict(PINNED)
    disable = opencv_disable(cpu_flags())
    if disable:
        env["OPENCV_CPU_DISABLE"] = disable
    return env


def pin() -> None:
    """Set the variables of :func:`wanted` that are not set yet. Call before numpy, torch or cv2 is
    imported: each reads them once, when it loads. ``GRASPGEN_NUMERICS=natural`` sets none."""
    if os.environ.get(OFF) == "natural":
        return
    for key, value in wanted().items():
        os.environ.setdefault(key, value)


def effective() -> dict[str, dict[str, str | None]]:
    """The variables whose value in this process differs from :func:`wanted`
    (``{key: {"wanted": ..., "set": ...}}``); empty when the run computes the project's bytes."""
    return {k: {"wanted": v, "set": os.environ.get(k)} for k, v in wanted().items() if os.environ.get(k) != v}


def worker_env() -> dict[str, str]:
    """The pinned variables as this process has them, for workers started elsewhere (Ray's runtime_env)."""
    return {k: os.environ[k] for k in wanted() if k in os.environ}
