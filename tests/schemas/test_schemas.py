"""Every field of every Arrow schema is documented in ``schemas/README.md``, where its docs are.

The page has one section a schema (``## render``, ``## Shard rows``, ...) whose table has one row a top-level
field (its name in backticks in the first cell); a field of a struct is documented by a ``{a, b, c}`` list
in its top-level field's row, one list a struct, naming exactly that struct's fields. The shared types
(Image, Mask) are ``struct{...}`` lists in "Conventions" and count for every row.
"""

import re
from pathlib import Path

import pyarrow as pa

import schemas

DOC = (Path(schemas.__file__).parent / "README.md").read_text()

# the section of schemas/README.md that documents each schema
SECTIONS = {"rejects": "Rejects ledger (every stage)", "scenes": "scenes / dedup", "dedup": "scenes / dedup",
            "render": "render", "ground": "ground", "grasp": "grasp", "filter": "filter", "split": "split",
            "shard": "Shard rows"}
ALL_SCHEMAS = dict(schemas.BY_STAGE, rejects=schemas.REJECTS, shard=schemas.SHARD)


def sections(doc: str) -> dict[str, str]:
    """{heading: its text} of every ``## heading`` of the page."""
    parts = re.split(r"^## (.+)$", doc, flags=re.M)
    return {parts[i].strip(): parts[i + 1] for i in range(1, len(parts), 2)}


def rows(text: str) -> dict[str, str]:
    """{field name: the meaning cell of its row} of the two-column tables in ``text`` (a first cell may name
    several fields: ``| `width`, `height` | ... |``; ``\\|`` inside a cell is no column break)."""
    out = {}
    for line in text.splitlines():
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]] if line.startswith("|") else []
        if len(cells) == 2:
            out.update({name: cells[1] for name in re.findall(r"`([a-z_0-9]+)`", cells[0])})
    return out


def brace_lists(text: str) -> set[frozenset[str]]:
    """The names of every ``{a, b: type, c: [h, w]}`` list in ``text`` (a name is what comes before ``:``)."""
    out = set()
    for inner in re.findall(r"\{([^{}]*)\}", text):
        inner = re.sub(r"\[[^\]]*\]", "", inner)
        out.add(frozenset(item.split(":")[0].strip() for item in inner.split(",")))
    return out


def structs(t: pa.DataType):
    """Every struct type in ``t`` (itself included), through lists."""
    if pa.types.is_struct(t):
        yield t
        for f in t:
            yield from structs(f.type)
    elif pa.types.is_list(t):
        yield from structs(t.value_type)


def undocumented(doc: str, all_schemas: dict[str, pa.Schema]) -> list[str]:
    """``schema.field`` for each top-level field without its own row in its schema's section, and
    ``schema.field: {names}`` for each struct within it whose field list is not in that row (nor a shared
    type of "Conventions")."""
    by_heading = sections(doc)
    shared = brace_lists(by_heading["Conventions"])
    missing = []
    for name, schema in all_schemas.items():
        documented = rows(by_heading[SECTIONS[name]])
        for f in schema:
            if f.name not in documented:
                missing.append(f"{name}.{f.name}")
                continue
            lists = brace_lists(documented[f.name]) | shared
            missing += [f"{name}.{f.name}: {{{', '.join(s.names)}}}" for s in structs(f.type)
                        if frozenset(s.names) not in lists]
    return missing


def test_every_field_of_every_schema_is_documented():
    assert set(SECTIONS) == set(ALL_SCHEMAS)  # a new schema needs its section here and in the page
    missing = undocumented(DOC, ALL_SCHEMAS)
    assert not missing, f"fields not documented where schemas/README.md documents them: {missing}"


def test_a_field_missing_from_its_row_or_section_fails():
    # the render row of `objects` without `pose` in its object list: the render objects' struct is undocumented
    doc = DOC.replace("list of `{object_index, mask, parts, pose}`", "list of `{object_index, mask, parts}`")
    assert doc != DOC
    assert undocumented(doc, ALL_SCHEMAS) == ["render.objects: {object_index, mask, parts, pose}"]
    # the ground section loses its `backend`, `model` row; naming the fields elsewhere on the page is not enough
    ground = sections(DOC)["ground"]
    doc = DOC.replace(ground, ground.replace("| `backend`, `model` | ground backend and model id |\n", ""))
    assert doc != DOC and "`backend`, `model`" in doc
    assert undocumented(doc, ALL_SCHEMAS) == ["ground.backend", "ground.model"]
    # a field of a nested struct (a shard part's `area`) dropped from its list
    doc = DOC.replace("`parts` list of `{part_index, name, mask, bbox, area}` (most graspable first)",
                      "`parts` list of `{part_index, name, mask, bbox}` (most graspable first)")
    assert doc != DOC
    assert undocumented(doc, ALL_SCHEMAS) == ["shard.objects: {part_index, name, mask, bbox, area}"]
    # a schema field the page does not have
    extra = {"grasp": pa.schema(list(schemas.GRASP) + [pa.field("jaw_width", pa.float32())])}
    assert undocumented(DOC, extra) == ["grasp.jaw_width"]


def test_shard_section_exists_for_the_dataset_card():
    assert re.search(r"^## Shard rows", DOC, flags=re.M)
