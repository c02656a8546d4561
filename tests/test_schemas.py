import re
from pathlib import Path

import pyarrow as pa

import schemas

DOC = (Path(schemas.__file__).parent / "README.md").read_text()


def _names(t: pa.DataType):
    if pa.types.is_struct(t):
        for f in t:
            yield f.name
            yield from _names(f.type)
    elif pa.types.is_list(t):
        yield from _names(t.value_type)


def test_every_field_of_every_schema_is_documented():
    documented = set(re.findall(r"`([a-z_0-9]+)`", DOC)) | set(re.findall(r"[{ ,]([a-z_0-9]+)[,}]", DOC))
    all_schemas = dict(schemas.BY_STAGE, rejects=schemas.REJECTS, shard=schemas.SHARD)
    missing = set()
    for name, schema in all_schemas.items():
        for f in schema:
            for n in [f.name, *_names(f.type)]:
                if n not in documented:
                    missing.add(f"{name}.{n}")
    assert not missing, f"fields not documented in schemas/README.md: {sorted(missing)}"


def test_shard_section_exists_for_the_dataset_card():
    assert re.search(r"^## Shard rows", DOC, flags=re.M)
