"""The report's plot tables hold counts worked out by hand from tiny inputs; the figures are the same bytes
on a rerun; dvc.yaml's plots name exactly what the report writes; no shards means no preview, said plainly."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from stages.report import Grasps, ReportConfig, language_stats
from stages.report_plots import (per_group_table, plot_tables, rejects_table, split_table, table_csv,
                                 torque_table, vocabulary_table, description_words_table, write_plots)

ROOT = Path(__file__).resolve().parents[3]


def test_description_words_table_counts_scenes_per_ten_word_bin():
    scenes = [{"description": "A steel knife and a fork on a table.", "objects": [], "instructions": []},  # 9 words
              {"description": " ".join(["w"] * 25), "objects": [], "instructions": []},
              {"description": " ".join(["w"] * 29), "objects": [], "instructions": []},
              {"description": " ".join(["w"] * 130), "objects": [], "instructions": []}]
    t = description_words_table(language_stats(scenes))
    counts = dict(zip(t.column("words"), t.column("descriptions")))
    assert counts == {"0-9": 1, "10-19": 0, "20-29": 2, "30-39": 0, "40-49": 0, "50-59": 0, "60-69": 0,
                      "70-79": 0, "80-89": 0, "90-99": 0, ">=100": 1}
    assert table_csv(t).splitlines()[:3] == ["words,descriptions", "0-9,1", "10-19,0"]


def test_vocabulary_table_keeps_the_top_n_most_frequent_first():
    scenes = [{"description": "d", "instructions": [],
               "objects": [{"name": "mug", "parts": ["handle", "body"]}, {"name": "knife", "parts": ["handle"]}]},
              {"description": "d", "instructions": [],
               "objects": [{"name": "mug", "parts": ["handle", "rim"]}]}]
    lang = language_stats(scenes)
    objects = vocabulary_table(lang, "object_names", 1)
    assert objects.columns == ("object", "mentions") and objects.rows == (("mug", 2),)
    parts = vocabulary_table(lang, "part_names", 3)
    assert parts.rows == (("handle", 3), ("body", 1), ("rim", 1))  # ties by name
    assert "top 3 of 3 distinct part names, 5 mentions" in parts.note


def test_split_table_has_one_row_per_side_and_measure():
    split = {"images": {"base": 7, "new": 3}, "categories": {"total": 5, "base": 4, "new": 1},
             "objects": {"base": 20, "new": 2}}
    t = split_table(split)
    assert {r[0]: r[3] for r in t.rows} == {"base categories": 4, "base objects": 20, "base images": 7,
                                             "new categories": 1, "new objects": 2, "new images": 3}


def test_torque_table_bins_by_hand():
    # T~ < 0 (jaws miss), two T~ = 0, one below the first log edge 1e-4, two in [10^-0.5, 10^-0.25) (0.5),
    # one exactly on the edge 10^0 (goes to [1, 10^0.25)), one above the last edge 1e4
    torque = np.array([-0.5, 0.0, 0.0, 5e-5, 0.5, 0.5, 1.0, 3e4])
    reason = np.array(["torque", "torque", "torque", None, None, "jaw_collision", None, "not_owned"], dtype=object)
    t = torque_table(torque, reason)
    assert len(t.rows) == 2 + 1 + 32 + 1  # T<0, T=0, underflow, 4 bins a decade over 1e-4..1e4, overflow
    grasps = t.column("grasps")
    assert sum(grasps) == 8
    # row 3 + k + 16 holds [10^(k/4), 10^((k+1)/4)): 0.5 has k = -2, 1.0 has k = 0
    nonzero = {i: g for i, g in enumerate(grasps) if g}
    assert nonzero == {0: 1, 1: 2, 2: 1, 17: 2, 19: 1, 35: 1}
    row = dict(zip(t.columns, t.rows[17]))
    assert (row["positive"], row["jaw_collision"], row["not_owned"], row["torque"]) == (1, 1, 0, 0)
    assert row["low"] == pytest.approx(10 ** -0.5) and row["high"] == pytest.approx(10 ** -0.25)
    assert dict(zip(t.columns, t.rows[35]))["not_owned"] == 1 and t.rows[35][2] == np.inf
    assert t.rows[1][3:] == (2, 0, 2, 0, 0)  # T=0: two grasps, both negatives for T~
    labels = t.column("bin")
    assert labels == sorted(labels) and labels[0] == "00 T<0" and labels[19] == "19 1-1.78"


def test_per_group_tables_from_hand_made_grasps():
    # sample 0, object 0: part 0 has 3 grasps (2 positive), part 1 one negative; sample 1, object 0, part 0:
    # 2 grasps, both positive
    keys = np.array([[0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 1], [1, 0, 0], [1, 0, 0]])
    positive = np.array([True, True, False, False, True, True])
    g = Grasps(torque=np.where(positive, 1.0, -1.0), positive=positive,
               reason=np.array([None if p else "torque" for p in positive], dtype=object), keys=keys,
               positive_per_sample=np.array([2, 2]))
    parts = per_group_table("grasps_per_part", "part", *g.per_group("part"))
    assert parts.columns == ("grasps", "parts_stored", "parts_positive")
    assert parts.rows == ((0, 0, 1), (1, 1, 0), (2, 1, 2), (3, 1, 0))
    objects = per_group_table("grasps_per_object", "object", *g.per_group("object"))
    assert objects.rows == ((0, 0, 0), (1, 0, 0), (2, 1, 2), (3, 0, 0), (4, 1, 0))
    assert per_group_table("grasps_per_part", "part", np.zeros(0), np.zeros(0)).rows == ((0, 0, 0),)


def test_rejects_table_in_dag_order_then_most_frequent():
    stages = {"shard": {"reasons": {"nothing_to_ship": 1}, "item_reasons": {"instruction_dropped": 4}},
              "dedup": {"reasons": {"near_duplicate": 2}, "item_reasons": {}},
              "ground": {"reasons": {"blank_image": 1, "objects_missing": 3}, "item_reasons": {"part_too_small": 2}}}
    t = rejects_table(stages, {"scenes": 10, "rejected": 7, "in_shards": 3})
    assert [(r[1], r[2], r[3], r[4]) for r in t.rows] == [
        ("dedup", "near_duplicate", "sample", 2),
        ("ground", "objects_missing", "sample", 3), ("ground", "blank_image", "sample", 1),
        ("ground", "part_too_small", "item", 2),
        ("shard", "nothing_to_ship", "sample", 1), ("shard", "instruction_dropped", "item", 4)]
    assert t.rows[0][0] == "dedup: near_duplicate (samples)"
    assert "7 of 10 scenes rejected" in t.note and "6 items" in t.note


def _metrics():
    scenes = [{"description": "A mug on a table.", "instructions": [{"level": "object", "text": "Give me the mug."}],
               "objects": [{"name": "mug", "parts": ["handle", "body"]}]}]
    return {
        "language": language_stats(scenes),
        "split": {"images": {"base": 1, "new": 0}, "categories": {"total": 1, "base": 1, "new": 0},
                  "objects": {"base": 1, "new": 0}},
        "stages": {"ground": {"reasons": {"blank_image": 1}, "item_reasons": {}}},
        "accounting": {"scenes": 2, "rejected": 1, "in_shards": 1},
    }


def _tables():
    torque = np.array([-1.0, 0.0, 0.2, 0.3, 4.0])
    reason = np.array(["torque", "torque", None, "jaw_collision", None], dtype=object)
    parts = (np.array([3.0, 2.0]), np.array([1.0, 1.0]))
    return plot_tables(_metrics(), torque, reason, parts, (np.array([5.0]), np.array([2.0])), top_n=5)


def test_figures_and_tables_are_the_same_bytes_on_a_rerun(tmp_path):
    import cv2

    a = write_plots(_tables(), tmp_path / "a")
    b = write_plots(_tables(), tmp_path / "b")
    names = {p.name for p in a}
    assert names == {f"{n}.{ext}" for n in ("description_words", "object_names", "part_names", "split", "torque",
                                            "grasps_per_part", "grasps_per_object", "rejects") for ext in ("png", "csv")}
    for pa_, pb in zip(a, b):
        assert pa_.read_bytes() == pb.read_bytes(), pa_.name
    png = (tmp_path / "a" / "torque.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and b"Software" not in png and b"atplotlib" not in png
    img = cv2.imread(str(tmp_path / "a" / "torque.png"))
    assert img.shape[1] == 640  # 6.4 in at 100 dpi
    assert (tmp_path / "a" / "rejects.csv").read_text() == (
        "label,stage,reason,kind,count\nground: blank_image (samples),ground,blank_image,sample,1\n")


def test_a_dollar_in_a_name_is_drawn_as_text(tmp_path):
    m = _metrics()
    m["language"]["object_names"]["top"] = {"$5 bill": 2, "mug $": 1}
    tables = plot_tables(m, np.zeros(0), np.zeros(0, object), (np.zeros(0), np.zeros(0)),
                         (np.zeros(0), np.zeros(0)))
    write_plots(tables, tmp_path)  # mathtext would fail on an unbalanced "$"
    assert (tmp_path / "object_names.csv").read_text().splitlines()[1] == "$5 bill,2"


def test_config_ranges():
    with pytest.raises(ValueError, match="top_n"):
        ReportConfig(top_n=26)
    with pytest.raises(ValueError, match="preview"):
        ReportConfig(preview=-1)
    assert ReportConfig().plots_dir == "report" and ReportConfig().preview == 16


def test_dvc_plots_name_what_the_report_writes():
    dvc = yaml.safe_load((ROOT / "dvc.yaml").read_text())
    assert {"report": {"cache": False}} in dvc["stages"]["report"]["outs"]
    deps = dvc["stages"]["report"]["deps"]
    assert "shards" in deps and "stages/report_plots.py" in deps
    tables = {t.name: t for t in _tables()}
    images, series = set(), {}
    for entry in dvc["plots"]:
        if isinstance(entry, str):
            images.add(entry)
        else:
            (path, props), = entry.items()
            series[path] = props
    assert images == {f"report/{n}.png" for n in tables} | {"report/preview.png"}
    assert set(series) == {f"report/{n}.csv" for n in tables}
    for path, props in series.items():
        columns = tables[Path(path).stem].columns
        ys = props["y"] if isinstance(props["y"], list) else [props["y"]]
        assert props["x"] in columns and set(ys) <= set(columns), path
    assert "/report/" in (ROOT / ".gitignore").read_text().splitlines()


def test_the_report_says_so_when_there_are_no_shards(tmp_path, capsys):
    from pipeline.runner import make_stage
    from stages import get_stage

    params = {"report": {"plots_dir": str(tmp_path / "report"), "preview": 4},
              "shard": {"out_dir": str(tmp_path / "no-shards")}}
    stage = make_stage(get_stage("report"), params)
    (tmp_path / "report").mkdir()
    (tmp_path / "report" / "preview.png").write_bytes(b"stale")  # from an earlier run: must not survive
    g = Grasps(torque=np.array([0.5]), positive=np.array([True]), reason=np.array([None], dtype=object),
               keys=np.array([[0, 0, 0]]), positive_per_sample=np.array([1]))
    stage.write_report(_metrics(), g)
    err = capsys.readouterr().err
    assert "no shard directory" in err and "no-shards" in err and "preview.png not written" in err
    assert not (tmp_path / "report" / "preview.png").exists()
    assert (tmp_path / "report" / "torque.csv").read_text().splitlines()[1:3] == [
        "00 T<0,-inf,0.0,0,0,0,0,0", "01 T=0,0.0,0.0,0,0,0,0,0"]
