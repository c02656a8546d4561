"""The report's plots: PNG figures of the numbers in metrics.json and of the filter's T~ values, each with a
CSV table of exactly the plotted values beside it (``<name>.png`` + ``<name>.csv``; the tables are what
``dvc plots`` reads, see the ``plots:`` section of dvc.yaml).

=====================  ========================================================================
``description_words``  words per scene description in 10-word bins (the paper's Fig. 2b)
``object_names``       the most frequent object names of the kept scenes (Fig. 2c, objects)
``part_names``         the most frequent part names (Fig. 2c, parts)
``split``              categories, objects and images on the base and the new side
``torque``             T~ of every filtered grasp: T~ < 0, T~ = 0, and T~ > 0 in log bins split by
                       what the cleaning made of it (positive, not_owned, jaw_collision)
``grasps_per_part``    parts by their number of stored and of positive grasps
``grasps_per_object``  objects likewise
``rejects``            samples and items rejected, by stage and reason
=====================  ========================================================================

Building the tables is pure (:func:`plot_tables`); :func:`write_plots` draws and writes them. The same
tables give the same bytes: matplotlib's default style whatever the local matplotlibrc says, a fixed size
and dpi, the Agg renderer, and no ``Software`` text in the PNG.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

STAGE_ORDER = ("scenes", "dedup", "render", "ground", "grasp", "filter", "split", "shard")
DPI = 100
WIDTH_IN = 6.4  # inches; 640 px at DPI
TORQUE_BINS_PER_DECADE = 4
TORQUE_DECADES = (-4, 4)  # T~ > 0 in log bins over [1e-4, 1e4), plus one bin below and one above
OUTCOMES = ("positive", "torque", "not_owned", "jaw_collision")  # None -> positive, else negative_reason
COLOURS = {"base": "#3a6fb0", "new": "#d98c2b", "stored": "#9aa7b4", "positive": "#3f9b4f",
           "torque": "#8c8c8c", "not_owned": "#b5651d", "jaw_collision": "#c0392b",
           "sample": "#c0392b", "item": "#e0a458", "bar": "#3a6fb0"}


@dataclass(frozen=True)
class Table:
    """One plot's values: ``columns`` names and ``rows`` of plain values (str, int, float), written as CSV,
    plus what the figure says around them (``title``, a ``note`` under it)."""

    name: str
    columns: tuple[str, ...]
    rows: tuple[tuple, ...]
    title: str
    note: str = ""

    def column(self, name: str) -> list:
        i = self.columns.index(name)
        return [r[i] for r in self.rows]


# --- tables (pure) -----------------------------------------------------------------------------------


def description_words_table(language: dict) -> Table:
    """Scenes per 10-word bin of description length, from ``metrics["language"]``."""
    d = language.get("description_words", {})
    hist = d.get("histogram", {})
    note = (f"{language.get('scenes', 0)} kept scenes; mean {d['mean']:.1f} words, median {d['median']:.1f}, "
            f"range {d['min']}-{d['max']}" if d else "no kept scenes")
    return Table("description_words", ("words", "descriptions"), tuple((k, int(v)) for k, v in hist.items()),
                 "Words per scene description", note)


def vocabulary_table(language: dict, key: str, top_n: int) -> Table:
    """The ``top_n`` most frequent names of ``metrics["language"][key]`` (``object_names`` or
    ``part_names``), most frequent first (ties by name, as the metrics order them)."""
    d = language.get(key, {})
    top = list(d.get("top", {}).items())[:top_n]
    what = "object" if key == "object_names" else "part"
    return Table(key, (what, "mentions"), tuple((n, int(c)) for n, c in top),
                 f"Most frequent {what} names",
                 f"top {len(top)} of {d.get('distinct', 0)} distinct {what} names, {d.get('mentions', 0)} mentions")


def split_table(split: dict) -> Table:
    """Categories, objects and images per side, from ``metrics["split"]``; one row per (side, measure)
    with ``label`` "<side> <measure>"."""
    rows = tuple((f"{side} {measure}", side, measure, int(split[measure].get(side, 0)))
                 for side in ("base", "new") for measure in ("categories", "objects", "images"))
    c = split["categories"]
    return Table("split", ("label", "side", "measure", "count"), rows, "Base / new split",
                 f"{c.get('total', 0)} LVIS categories in this run: {c.get('base', 0)} base, {c.get('new', 0)} new "
                 f"(fixed by LVIS v1 train image counts);\nan image with any new-category object is new")


def torque_edges() -> np.ndarray:
    """Edges of the T~ > 0 log bins: 10^(k / TORQUE_BINS_PER_DECADE) over TORQUE_DECADES."""
    lo, hi = TORQUE_DECADES
    k = np.arange(lo * TORQUE_BINS_PER_DECADE, hi * TORQUE_BINS_PER_DECADE + 1)
    return 10.0 ** (k / TORQUE_BINS_PER_DECADE)


def torque_table(torque: np.ndarray, reason: np.ndarray) -> Table:
    """Grasps per T~ bin and outcome. Rows: ``T<0`` (the jaws miss the hull: T~ = -1/R), ``T=0`` (one
    contact), then T~ > 0 in the log bins of :func:`torque_edges` with an underflow bin ``(0, 1e-4)`` first
    and an overflow bin ``[1e4, inf)`` last; a bin [low, high) holds low <= T~ < high. ``bin`` labels start
    with the bin's two-digit position, so that sorting them (as ``dvc plots`` does) keeps the order.
    Columns per outcome (``positive``, or the ``negative_reason``) count the bin's grasps with it."""
    torque = np.asarray(torque, dtype=np.float64)
    outcome = np.array(["positive" if r is None else r for r in reason], dtype=object)
    edges = torque_edges()
    bounds = [(-np.inf, 0.0, "T<0"), (0.0, 0.0, "T=0"), (0.0, edges[0], f"0-{edges[0]:.3g}")]
    bounds += [(a, b, f"{a:.3g}-{b:.3g}") for a, b in zip(edges[:-1], edges[1:])]
    bounds += [(edges[-1], np.inf, f">={edges[-1]:.3g}")]
    bounds = [(a, b, f"{i:02d} {label}") for i, (a, b, label) in enumerate(bounds)]  # labels sort in bin order
    pos = torque > 0
    idx = np.searchsorted(edges, torque[pos], side="right")  # 0: below edges[0]; len(edges): at or above the last
    bin_of = np.full(len(torque), -1, np.int64)
    bin_of[torque < 0] = 0
    bin_of[torque == 0] = 1
    bin_of[pos] = 2 + idx
    rows = []
    for b, (low, high, label) in enumerate(bounds):
        sel = bin_of == b
        rows.append((label, float(low), float(high), int(sel.sum()),
                     *(int((outcome[sel] == o).sum()) for o in OUTCOMES)))
    n_pos = int((outcome == "positive").sum())
    note = (f"{len(torque)} grasps: {int((torque < 0).sum())} T~<0, {int((torque == 0).sum())} T~=0, "
            f"{int(pos.sum())} T~>0 of which {n_pos} positive after cleaning" if len(torque) else "no grasps")
    return Table("torque", ("bin", "low", "high", "grasps", *OUTCOMES), tuple(rows), "Torque surrogate T~", note)


def per_group_table(name: str, unit: str, stored: np.ndarray, positive: np.ndarray) -> Table:
    """Groups (parts or objects) with exactly k stored and with exactly k positive grasps, k = 0..max.
    ``stored`` / ``positive``: per group counts over the groups with at least one stored grasp."""
    stored = np.asarray(stored).astype(np.int64)
    positive = np.asarray(positive).astype(np.int64)
    top = int(max(stored.max(initial=0), positive.max(initial=0)))
    s, p = np.bincount(stored, minlength=top + 1), np.bincount(positive, minlength=top + 1)
    rows = tuple((k, int(s[k]), int(p[k])) for k in range(top + 1))
    note = (f"{len(stored)} {unit}s with a stored grasp; mean {stored.mean():.2f} stored, "
            f"{positive.mean():.2f} positive" if len(stored) else f"no {unit} has a stored grasp")
    return Table(name, ("grasps", f"{unit}s_stored", f"{unit}s_positive"), rows, f"Grasps per {unit}", note)


def rejects_table(stages: dict, accounting: dict) -> Table:
    """Rejects by stage and reason (``metrics["stages"]``): ``kind`` ``sample`` for whole samples,
    ``item`` for objects or parts dropped within a sample; stages in DAG order, then most frequent first;
    ``label`` "<stage>: <reason> (<kind>s)"."""
    rows = []
    order = [s for s in STAGE_ORDER if s in stages] + sorted(set(stages) - set(STAGE_ORDER))
    for stage in order:
        for kind, key in (("sample", "reasons"), ("item", "item_reasons")):
            for reason, n in sorted(stages[stage].get(key, {}).items(), key=lambda kv: (-kv[1], kv[0])):
                rows.append((f"{stage}: {reason} ({kind}s)", stage, reason, kind, int(n)))
    note = (f"{accounting.get('rejected', 0)} of {accounting.get('scenes', 0)} scenes rejected, "
            f"{accounting.get('in_shards', 0)} in shards; "
            f"{sum(r[4] for r in rows if r[3] == 'item')} items dropped within samples")
    return Table("rejects", ("label", "stage", "reason", "kind", "count"), tuple(rows), "Rejects by stage and reason",
                 note)


def plot_tables(metrics: dict, torque: np.ndarray, reason: np.ndarray, part_counts: tuple[np.ndarray, np.ndarray],
                object_counts: tuple[np.ndarray, np.ndarray], top_n: int = 20) -> list[Table]:
    """Every plot's table, from metrics.json's dict and the filter's grasps: ``torque`` / ``reason`` (G,)
    T~ and ``negative_reason`` per grasp; ``part_counts`` / ``object_counts`` (stored, positive) grasps per
    part / object (``stages.report.Grasps.per_group``)."""
    language = metrics.get("language", {})
    return [
        description_words_table(language),
        vocabulary_table(language, "object_names", top_n),
        vocabulary_table(language, "part_names", top_n),
        split_table(metrics["split"]),
        torque_table(torque, reason),
        per_group_table("grasps_per_part", "part", *part_counts),
        per_group_table("grasps_per_object", "object", *object_counts),
        rejects_table(metrics["stages"], metrics["accounting"]),
    ]


# --- drawing -----------------------------------------------------------------------------------------


def _bar_labels(ax, bars, values: Sequence[int], horizontal: bool = False) -> None:
    for bar, v in zip(bars, values):
        if not v:
            continue
        if horizontal:
            ax.annotate(str(v), (bar.get_width(), bar.get_y() + bar.get_height() / 2), xytext=(3, 0),
                        textcoords="offset points", va="center", fontsize=7)
        else:
            ax.annotate(str(v), (bar.get_x() + bar.get_width() / 2, bar.get_height()), xytext=(0, 2),
                        textcoords="offset points", ha="center", fontsize=7)


def _empty(ax, text: str) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="#555555")
    ax.set_xticks([])
    ax.set_yticks([])


def _draw_description_words(fig, t: Table) -> None:
    ax = fig.subplots()
    values = t.column("descriptions")
    bars = ax.bar(range(len(values)), values, color=COLOURS["bar"], width=0.85)
    _bar_labels(ax, bars, values)
    ax.set_xticks(range(len(values)), t.column("words"), rotation=0, fontsize=8)
    ax.set_xlabel("words per description")
    ax.set_ylabel("descriptions")
    if not values:
        _empty(ax, "no kept scenes")


def _draw_vocabulary(fig, t: Table) -> None:
    ax = fig.subplots()
    names, values = t.column(t.columns[0]), t.column("mentions")
    bars = ax.barh(range(len(values)), values, color=COLOURS["bar"], height=0.8)
    _bar_labels(ax, bars, values, horizontal=True)
    ax.set_yticks(range(len(values)), names, fontsize=8)
    ax.invert_yaxis()  # most frequent on top
    ax.set_xlabel("mentions")
    ax.margins(x=0.1)
    if not values:
        _empty(ax, "no names")


def _draw_split(fig, t: Table) -> None:
    axes = fig.subplots(1, 3)
    for ax, measure in zip(axes, ("categories", "objects", "images")):
        rows = [r for r in t.rows if r[2] == measure]
        sides, values = [r[1] for r in rows], [r[3] for r in rows]
        bars = ax.bar(sides, values, color=[COLOURS[s] for s in sides], width=0.6)
        _bar_labels(ax, bars, values)
        ax.set_title(measure, fontsize=10)
        ax.margins(y=0.12)


def _draw_torque(fig, t: Table) -> None:
    left, right = fig.subplots(1, 2, width_ratios=[1, 4])
    labels = t.column("bin")  # T<0, T=0, then the log bins of T~ > 0
    stack = {o: np.array(t.column(o)) for o in OUTCOMES}
    # T~ <= 0: one bar each for T~ < 0 and T~ = 0 (every such grasp is a negative, reason "torque")
    nonpos = np.array(t.column("grasps")[:2])
    bars = left.bar(["< 0", "= 0"], nonpos, color=COLOURS["torque"], width=0.6)
    _bar_labels(left, bars, list(nonpos))
    left.set_xlabel(_math("T~"), parse_math=True)
    left.set_ylabel("grasps")
    left.margins(y=0.12)
    # T~ > 0: log bins, stacked by outcome
    x = np.arange(len(labels) - 2)
    bottom = np.zeros(len(x))
    for o in OUTCOMES:
        h = stack[o][2:]
        if h.any():
            right.bar(x, h, bottom=bottom, width=1.0, color=COLOURS[o], label=o, edgecolor="white", linewidth=0.3)
        bottom += h
    edges = torque_edges()
    decades = range(0, len(edges), TORQUE_BINS_PER_DECADE)
    # bar i + 1 is [edges[i], edges[i + 1]); the edge edges[i] sits between bars i and i + 1
    right.set_xticks([i + 0.5 for i in decades], [f"1e{round(np.log10(edges[i]))}" for i in decades], fontsize=8)
    right.set_xlim(-0.5, len(x) - 0.5)
    right.set_xlabel(_math("T~ > 0 (log bins; first and last bar: below 1e-4, 1e4 and above)"), parse_math=True)
    if bottom.any():
        right.legend(fontsize=8, frameon=False)


def _draw_per_group(fig, t: Table) -> None:
    ax = fig.subplots()
    k = np.array(t.column("grasps"))
    stored, positive = t.column(t.columns[1]), t.column(t.columns[2])
    unit = t.columns[1].split("s_")[0]
    ax.bar(k - 0.2, stored, width=0.4, color=COLOURS["stored"], label="stored grasps")
    ax.bar(k + 0.2, positive, width=0.4, color=COLOURS["positive"], label="positive grasps")
    ax.set_xlabel(f"grasps per {unit}")
    ax.set_ylabel(f"{unit}s")
    if len(k) and len(k) <= 30:
        ax.set_xticks(k)
    ax.tick_params(axis="x", labelsize=8)
    if len(k):
        ax.legend(fontsize=8, frameon=False)
    else:
        _empty(ax, t.note)


def _draw_rejects(fig, t: Table) -> None:
    ax = fig.subplots()
    if not t.rows:
        _empty(ax, "no rejects: every scene reached a shard, nothing was dropped")
        return
    labels = [f"{s}: {r}" for s, r in zip(t.column("stage"), t.column("reason"))]
    kinds, values = t.column("kind"), t.column("count")
    bars = ax.barh(range(len(values)), values, color=[COLOURS[k] for k in kinds], height=0.8)
    _bar_labels(ax, bars, values, horizontal=True)
    ax.set_yticks(range(len(values)), labels, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("rejected")
    ax.margins(x=0.1)
    from matplotlib.patches import Patch

    ax.legend(handles=[Patch(color=COLOURS[k], label=f"{k}s") for k in ("sample", "item") if k in kinds],
              fontsize=8, frameon=False, loc="lower right")


DRAW: dict[str, tuple[Callable, Callable[[Table], float]]] = {  # name -> (draw, figure height in inches)
    "description_words": (_draw_description_words, lambda t: 3.6),
    "object_names": (_draw_vocabulary, lambda t: 1.3 + 0.2 * max(1, len(t.rows))),
    "part_names": (_draw_vocabulary, lambda t: 1.3 + 0.2 * max(1, len(t.rows))),
    "split": (_draw_split, lambda t: 3.2),
    "torque": (_draw_torque, lambda t: 3.6),
    "grasps_per_part": (_draw_per_group, lambda t: 3.4),
    "grasps_per_object": (_draw_per_group, lambda t: 3.4),
    "rejects": (_draw_rejects, lambda t: 1.3 + 0.2 * max(3, len(t.rows))),
}


def _math(text: str) -> str:
    """``text`` for a mathtext label: "$" escaped, "T~" as T with a tilde."""
    return text.replace("$", r"\$").replace("T~", r"$\tilde{T}$")


def render_png(t: Table) -> bytes:
    """The figure of table ``t`` as PNG bytes (deterministic for equal tables)."""
    import matplotlib
    import matplotlib.style
    from matplotlib.figure import Figure

    draw, height = DRAW[t.name]
    style = {"font.size": 9, "axes.titlesize": 10, "axes.spines.top": False, "axes.spines.right": False,
             "text.parse_math": False}  # names from the data are plain text, "$" included
    with matplotlib.style.context("default"), matplotlib.rc_context(style):
        fig = Figure(figsize=(WIDTH_IN, height(t)), dpi=DPI, layout="constrained")
        draw(fig, t)
        fig.suptitle(_math(f"{t.title}\n{t.note}" if t.note else t.title), fontsize=10, parse_math=True)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


def table_csv(t: Table) -> str:
    """The table as CSV text: a header row, then one line per row (``\\n`` line ends)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(t.columns)
    w.writerows(t.rows)
    return buf.getvalue()


def _write_bytes(data: bytes, path: Path) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def write_plots(tables: Sequence[Table], out_dir: Path) -> list[Path]:
    """``<name>.png`` and ``<name>.csv`` for every table in ``out_dir`` (created); the paths written."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for t in tables:
        png, table = out_dir / f"{t.name}.png", out_dir / f"{t.name}.csv"
        _write_bytes(render_png(t), png)
        _write_bytes(table_csv(t).encode(), table)
        written += [png, table]
    return written
