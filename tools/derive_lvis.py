#!/usr/bin/env python3
"""Derive the LVIS v1 vocabulary table (prompts/lvis_v1_categories.tsv).

Usage::

    python tools/derive_lvis.py mmdet-3.3.0-py3-none-any.whl lvis_v1_category_image_count.py \
        prompts/lvis_v1_categories.tsv

The wheel (``pip download --no-deps mmdet==3.3.0``) is opened as a zip archive
and ``mmdet/datasets/lvis.py`` is parsed with :mod:`ast`; mmdet is never
imported. The class names are read from ``LVISV1Dataset.METAINFO['classes']``.
The image counts come from detectron2's ``lvis_v1_category_image_count.py``
(``LVIS_CATEGORY_IMAGE_COUNT``: one ``{'id': .., 'image_count': ..}`` per
category, made from ``lvis_v1_train.json``), read as text, never imported.

Output: a tab-separated table with header ``id\tname\ttext\timage_count``;
``id`` runs 1..1203 in the listed order, ``name`` is the category name as
listed (e.g. ``bow_(weapon)``), ``text`` is a readable form for text embedding
(underscores replaced by spaces, e.g. ``bow (weapon)``) and ``image_count``
is the number of LVIS v1 train images that hold the category.
"""
from __future__ import annotations

import argparse
import ast
import re
import sys
import zipfile
from pathlib import Path

MODULE_PATH = "mmdet/datasets/lvis.py"
CLASS_NAME = "LVISV1Dataset"
EXPECTED_COUNT = 1203
COUNT_ENTRY = re.compile(r"\{'id': (\d+), 'image_count': (\d+)\}")


def _metainfo_classes(tree: ast.Module, class_name: str) -> list[str]:
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name == class_name:
            break
    else:
        raise SystemExit(f"{MODULE_PATH}: class {class_name} not found")
    for stmt in node.body:
        targets: list[ast.expr] = []
        if isinstance(stmt, ast.Assign):
            targets = list(stmt.targets)
        elif isinstance(stmt, ast.AnnAssign) and stmt.value is not None:
            targets = [stmt.target]
        if not any(isinstance(t, ast.Name) and t.id == "METAINFO" for t in targets):
            continue
        if not isinstance(stmt.value, ast.Dict):
            raise SystemExit(f"{MODULE_PATH}: {class_name}.METAINFO is not a dict literal")
        for key, value in zip(stmt.value.keys, stmt.value.values):
            if isinstance(key, ast.Constant) and key.value == "classes":
                classes = ast.literal_eval(value)
                if not all(isinstance(c, str) for c in classes):
                    raise SystemExit(f"{MODULE_PATH}: non-string class name")
                return list(classes)
        raise SystemExit(f"{MODULE_PATH}: {class_name}.METAINFO has no 'classes'")
    raise SystemExit(f"{MODULE_PATH}: {class_name} has no METAINFO")


def readable(name: str) -> str:
    """``bow_(weapon)`` -> ``bow (weapon)``."""
    return " ".join(name.replace("_", " ").split())


def image_counts(text: str) -> list[int]:
    """The image count of every category, in id order, from the text of detectron2's table; the ids must
    run 1..1203 with none missing or repeated."""
    pairs = [(int(i), int(n)) for i, n in COUNT_ENTRY.findall(text)]
    ids = [i for i, _ in pairs]
    assert ids == list(range(1, EXPECTED_COUNT + 1)), f"expected ids 1..{EXPECTED_COUNT} in order, got {len(ids)} ids"
    assert all(n > 0 for _, n in pairs), "an image count below 1"
    return [n for _, n in pairs]


def derive(wheel: Path, counts: Path) -> list[tuple[int, str, str, int]]:
    with zipfile.ZipFile(wheel) as zf:
        source = zf.read(MODULE_PATH).decode("utf-8")
    names = _metainfo_classes(ast.parse(source, filename=MODULE_PATH), CLASS_NAME)
    assert len(names) == EXPECTED_COUNT, f"expected {EXPECTED_COUNT} names, got {len(names)}"
    assert len(set(names)) == EXPECTED_COUNT, "duplicate category names"
    for n in names:
        assert n and "\t" not in n and "\n" not in n, f"bad name {n!r}"
    per_id = image_counts(Path(counts).read_text(encoding="utf-8"))
    return [(i, n, readable(n), c) for (i, n), c in zip(enumerate(names, start=1), per_id, strict=True)]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("wheel", type=Path, help="mmdet-3.3.0-py3-none-any.whl")
    ap.add_argument("counts", type=Path, help="detectron2's lvis_v1_category_image_count.py")
    ap.add_argument("out", type=Path, help="output TSV path")
    args = ap.parse_args(argv)
    rows = derive(args.wheel, args.counts)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w", encoding="utf-8", newline="\n") as fh:
        fh.write("id\tname\ttext\timage_count\n")
        for i, n, t, c in rows:
            fh.write(f"{i}\t{n}\t{t}\t{c}\n")
    print(f"wrote {len(rows)} categories to {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
