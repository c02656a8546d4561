"""Test environment: one thread, no hub access, caches in a temp dir (DESIGN.md section 7)."""

from __future__ import annotations

import os
import tempfile

_tmp = tempfile.mkdtemp(prefix="graspgen-tests-")
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["HF_HUB_OFFLINE"] = "1"
os.environ["TRANSFORMERS_OFFLINE"] = "1"
os.environ["TOKENIZERS_PARALLELISM"] = "false"
os.environ.setdefault("HF_HOME", os.path.join(_tmp, "hf"))
os.environ.setdefault("HF_DATASETS_CACHE", os.path.join(_tmp, "hf-datasets"))
os.environ.setdefault("MPLCONFIGDIR", os.path.join(_tmp, "mpl"))

try:
    import torch

    torch.set_num_threads(1)
except ImportError:  # pragma: no cover
    pass
