"""Where the shipped catalog files live: ``prompts/catalog.yaml``, ``prompts/materials.yaml`` and
``prompts/lvis_v1_categories.tsv`` of this repository, the loaders' defaults."""
from __future__ import annotations

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
PROMPTS_DIR = REPO_ROOT / "prompts"
DEFAULT_CATALOG = PROMPTS_DIR / "catalog.yaml"
DEFAULT_MATERIALS = PROMPTS_DIR / "materials.yaml"
DEFAULT_LVIS = PROMPTS_DIR / "lvis_v1_categories.tsv"
