"""Base-to-new grasp evaluation with the target given (``python -m pipeline eval-grasps``).

For every (image, object) of the shards that has at least one teacher grasp
(:mod:`stages.grasp.teacher`: computed from the true masks, whatever backend labelled the shards), a
method predicts ONE grasp for that object, and the prediction succeeds iff it matches one of the object's
teacher grasps (:func:`stages.grasp.metric.grasp_success`: IoU > 0.25 and angle difference < 30 degrees).

The teacher is a random sample of the good grasps: the antipodal proposer draws ``per_part`` candidates
per part and the filter keeps the clean ones. With the grasp stage's 6 per part, about half survive the
cleaning, so a valid grasp that falls between two of the few survivors counts as a miss. The evaluation
therefore scores against a denser teacher as well (16 per part by default, the training labels' density),
and reports every density it is given side by side.
Objects are counted on the side of their LVIS category: ``base`` (seen) and ``new`` (unseen); ``H`` is
the harmonic mean, as in the paper's Table 5. The scene-level rate scores one grasp per image (the
method's most confident one over the image's objects) against every object's teacher grasps: the
reference protocol's single top grasp, but matched against any object.

The methods (the nets, two baselines, the labeller and the ceiling) are :mod:`stages.grasp.eval_methods`.

Honesty of the figures:

- **New means new to the net.** A net whose weights list the categories it trained on
  (``graspgen.train_categories``) has its ``new`` figure over the new-side objects of categories it never
  trained on; new-side objects of categories it trained on are left out of it and reported
  (``leaked_categories``, with a warning: :func:`leak_warnings`). A net whose weights do not say is scored
  over every new-side object, and the result says its figure cannot be checked.
- **Intervals.** Every base, new, H and scene rate carries a 95% interval (``<key>_ci``): Wilson for the
  rates, the delta method over the two Wilson intervals for H (:mod:`stages.grasp.intervals`).
- **The ceiling** (a second teacher draw) says how far below 1.0 a perfect labeller of the teacher's
  family lands; the **labeller** row is the pipeline's own labels scored the same way.
- **Per-category figures** only for categories with at least ``min_category_objects`` objects (30 by
  default: 24 of 30 objects is 0.63-0.90 at 95%); the others are counted, not shown.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from stages.grasp.antipodal import AntipodalParams
from stages.grasp.eval_methods import (CEILING, CEILING_STREAM, LabelDraw, Method, draw_labels, load_methods,
                                       method_names, net_categories)
from stages.grasp.intervals import harmonic_interval, wilson_interval
from stages.grasp.metric import grasp_success, harmonic_mean
from stages.grasp.teacher import SceneTargets, scene_targets

__all__ = ["Tally", "Tallies", "densities_of", "tally", "summarize", "evaluate", "leak_warnings",
           "load_methods", "method_names", "net_categories", "MIN_CATEGORY_OBJECTS"]

MIN_CATEGORY_OBJECTS = 30  # per-category figures only from this many objects (evaluate.min_category_objects)
_RATES = ("base", "new", "scene", "no_grasp")  # the Tally entries of a method


@dataclass
class Tally:
    hits: int = 0
    n: int = 0

    def add(self, ok: bool) -> None:
        self.hits += bool(ok)
        self.n += 1

    def merge(self, other: Tally) -> None:
        self.hits += other.hits
        self.n += other.n

    @property
    def rate(self) -> float | None:
        return self.hits / self.n if self.n else None

    @property
    def interval(self) -> list[float] | None:
        """The rate's 95% Wilson interval as [lower, upper] (None without objects)."""
        ci = wilson_interval(self.hits, self.n)
        return list(ci) if ci is not None else None


@dataclass
class Tallies:
    """The integer counts an evaluation is made of, per teacher density: ``counts[d]`` (rows, images,
    objects, no_teacher, base, new) and ``methods[d][name]`` (``base``, ``new``, ``scene``, ``no_grasp``:
    a :class:`Tally`, ``no_grasp`` counting the objects the method gave no grasp; ``categories``:
    {(category, side): Tally}). Tallies of disjoint row sets merge by adding (:meth:`merge`), so an
    evaluation spread over workers gives the figures of one made in one pass (:func:`summarize`)."""

    densities: list[int]
    counts: dict
    methods: dict

    @classmethod
    def empty(cls, densities: list[int], names: Iterable[str]) -> Tallies:
        names = list(names)
        return cls(densities,
                   {d: {"rows": 0, "images": 0, "objects": 0, "no_teacher": 0, "base": 0, "new": 0} for d in densities},
                   {d: {m: {**{k: Tally() for k in _RATES}, "categories": {}} for m in names} for d in densities})

    def merge(self, other: Tallies) -> Tallies:
        if other.densities != self.densities or other.methods.keys() != self.methods.keys():
            raise ValueError("tallies of different evaluations do not merge")
        for d in self.densities:
            for key, v in other.counts[d].items():
                self.counts[d][key] += v
            for name, t in other.methods[d].items():
                mine = self.methods[d][name]
                for key in _RATES:
                    mine[key].merge(t[key])
                for cat, k in t["categories"].items():
                    mine["categories"].setdefault(cat, Tally()).merge(k)
        return self


def densities_of(antipodal: AntipodalParams, teacher_per_part: Iterable[int | None] = (None,)) -> list[int]:
    """The teacher densities in order, once each (None: ``antipodal.per_part``, the grasp stage's)."""
    return list(dict.fromkeys(antipodal.per_part if d is None else int(d) for d in teacher_per_part))


def _scene_pick(scene: SceneTargets, preds) -> np.ndarray | None:
    scored = [(c, k) for k, (g, c) in enumerate(preds) if g is not None and c is not None]
    if scored:
        return preds[max(scored, key=lambda t: (t[0], -t[1]))[1]][0]
    sized = [(int(o.mask.sum()), -k) for k, (o, (g, _)) in enumerate(zip(scene.objects, preds)) if g is not None]
    return preds[-max(sized)[1]][0] if sized else None


def tally(rows: Iterable[dict], methods: Mapping[str, Method | LabelDraw], seed: int, antipodal: AntipodalParams,
          filter_config, teacher_per_part: Iterable[int | None] = (None,),
          progress: Callable[[int], None] | None = None) -> Tallies:
    """Score every method on ``rows`` against teachers of each density (:func:`evaluate`'s counts).
    Each row is scored on its own (its teacher, the baselines and the labellers draw from
    ``rng_for(seed, id, ...)``), so the tallies of any partition of the rows merge to those of all of them.
    A :class:`~stages.grasp.eval_methods.LabelDraw` is drawn on the row, at each density with its
    settings (once when they do not change), and offers :func:`~stages.grasp.eval_methods.best_label`."""
    densities = densities_of(antipodal, teacher_per_part)
    teachers = {d: dataclasses.replace(antipodal, per_part=d) for d in densities}
    out = Tallies.empty(densities, methods)
    for row in rows:
        scenes = {d: scene_targets(row, seed, teachers[d], filter_config, with_image=(k == 0))
                  for k, d in enumerate(densities)}
        first = scenes[densities[0]]
        keep = [k for k, o in enumerate(first.objects) if o.category_split in ("base", "new")]
        scene = dataclasses.replace(first, objects=[first.objects[k] for k in keep])
        preds = {name: m(scene) for name, m in methods.items() if not isinstance(m, LabelDraw)} if keep else {}
        drawn: dict = {}  # (stream, settings) -> the draw's label of each of the row's objects

        def labels(m: LabelDraw, d: int):
            key = (m.stream, m.settings(teachers[d]))
            if key not in drawn:
                drawn[key] = draw_labels(m, row, seed, teachers[d], filter_config)
            return [(drawn[key][k], None) for k in keep]

        for d in densities:
            c = out.counts[d]
            c["rows"] += 1
            objs = [scenes[d].objects[k] for k in keep]
            has = [len(o.teacher) > 0 for o in objs]
            c["no_teacher"] += len(row["objects"]) - sum(has)
            if not any(has):
                continue
            c["images"] += 1
            c["objects"] += sum(has)
            for o, h in zip(objs, has):
                c[o.category_split] += h
            every = np.concatenate([o.teacher for o in objs if len(o.teacher)])
            for name, m in methods.items():
                p = labels(m, d) if isinstance(m, LabelDraw) else preds[name]
                t = out.methods[d][name]
                for o, h, (g, _) in zip(objs, has, p):
                    if h:
                        ok = g is not None and grasp_success(g, o.teacher)
                        t[o.category_split].add(ok)
                        t["no_grasp"].add(g is None)
                        t["categories"].setdefault((o.category, o.category_split), Tally()).add(ok)
                pick = _scene_pick(scene, p)
                t["scene"].add(pick is not None and grasp_success(pick, every))
        if progress:
            progress(1)
    return out


def _pooled(tallies: Iterable[Tally]) -> Tally:
    out = Tally()
    for t in tallies:
        out.merge(t)
    return out


def _figures(base: Tally, new: Tally, scene: Tally) -> dict:
    """base, new, H and scene with their 95% intervals, and the object counts they are over."""
    h = harmonic_mean(base.rate, new.rate) if base.n and new.n else None
    h_ci = harmonic_interval(base.hits, base.n, new.hits, new.n)
    return {"base": base.rate, "base_ci": base.interval, "new": new.rate, "new_ci": new.interval,
            "H": h, "H_ci": list(h_ci) if h_ci is not None else None, "scene": scene.rate, "scene_ci": scene.interval,
            "base_objects": base.n, "new_objects": new.n, "images": scene.n}


def _trained_on(cats: dict, seen: frozenset[str] | None, new_all: Tally) -> tuple[Tally, dict]:
    """A net's new-side tally over categories it never trained on, and what was checked."""
    if seen is None:
        return new_all, {"known": False, "categories": None, "leaked_categories": [], "leaked_objects": 0}
    leaked = {c: k for (c, side), k in cats.items() if side == "new" and c in seen}
    unseen = _pooled(k for (c, side), k in cats.items() if side == "new" and c not in seen)
    check = {"known": True, "categories": len(seen), "leaked_categories": sorted(leaked),
             "leaked_objects": sum(k.n for k in leaked.values())}
    if leaked:
        check.update({"new_with_leaked": new_all.rate, "new_with_leaked_ci": new_all.interval,
                      "new_with_leaked_objects": new_all.n})
    return unseen, check


def _by_category(cats: dict, minimum: int) -> tuple[dict, dict]:
    shown = {c: {"split": side, "success": k.rate, "ci": k.interval, "objects": k.n}
             for (c, side), k in sorted(cats.items(), key=lambda kv: (str(kv[0][0]), str(kv[0][1])))
             if k.n >= minimum}
    left = {side: {"categories": sum(1 for (_, s), k in cats.items() if s == side and k.n < minimum),
                   "objects": sum(k.n for (_, s), k in cats.items() if s == side and k.n < minimum)}
            for side in ("base", "new")}
    return shown, left


def summarize(tallies: Tallies, train_categories: Mapping[str, frozenset[str] | None] | None = None,
              min_category_objects: int = MIN_CATEGORY_OBJECTS) -> dict:
    """The success rates of :func:`evaluate` from its counts (merged or not).

    ``train_categories``: {net method name: the categories its weights trained on, or None when they do
    not say} (:func:`~stages.grasp.eval_methods.net_categories`); a method named there is a net, whose
    ``new`` leaves out the new-side categories it trained on (module doc)."""
    train_categories = dict(train_categories or {})
    by_teacher = {}
    for d in tallies.densities:
        report = {}
        for name, t in tallies.methods[d].items():
            new = t["new"]
            check = None
            if name in train_categories:
                new, check = _trained_on(t["categories"], train_categories[name], t["new"])
            shown, left = _by_category(t["categories"], min_category_objects)
            report[name] = {**_figures(t["base"], new, t["scene"]), "no_grasp": t["no_grasp"].hits,
                            "by_category": shown, "categories_left_out": left}
            if check is not None:
                report[name]["train_categories"] = check
        by_teacher[str(d)] = {"objects": dict(tallies.counts[d]), "methods": report}
    head = by_teacher[str(tallies.densities[0])]
    leaked = {n: {"categories": m["train_categories"]["leaked_categories"],
                  "objects": m["train_categories"]["leaked_objects"]}
              for n, m in head["methods"].items() if m.get("train_categories", {}).get("leaked_categories")}
    unchecked = [n for n, m in head["methods"].items() if m.get("train_categories", {}).get("known") is False]
    return {"teacher_per_part": tallies.densities[0], "objects": head["objects"], "methods": head["methods"],
            "leaked_categories": leaked, "unchecked_nets": unchecked, "min_category_objects": min_category_objects,
            "ceiling_stream": CEILING_STREAM if CEILING in head["methods"] else None, "by_teacher": by_teacher}


def evaluate(rows: Iterable[dict], methods: Mapping[str, Method | LabelDraw], seed: int, antipodal: AntipodalParams,
             filter_config, teacher_per_part: Iterable[int | None] = (None,),
             progress: Callable[[int], None] | None = None,
             train_categories: Mapping[str, frozenset[str] | None] | None = None,
             min_category_objects: int = MIN_CATEGORY_OBJECTS) -> dict:
    """Success rates per method against teachers of one or more densities.

    ``teacher_per_part``: antipodal candidates per part for the teacher (None: ``antipodal.per_part``,
    the grasp stage's setting); the first is the headline. Each method predicts once per object; each
    density then scores those predictions against its own teacher (the labeller and ceiling rows are
    drawn per density). Returns ``{"teacher_per_part", "objects": counts, "methods": {name: {base, new,
    H, scene, each with <key>_ci, ..., by_category}}, "leaked_categories", "unchecked_nets",
    "by_teacher": {per_part: {"objects", "methods"}}}``. The same as ``summarize(tally(...), ...)``; the
    evaluate stage tallies slices of the rows on workers and merges them.
    """
    return summarize(tally(rows, methods, seed, antipodal, filter_config, teacher_per_part, progress),
                     train_categories, min_category_objects)


def leak_warnings(result: dict) -> list[str]:
    """One line for each net whose new figure leaves out categories it trained on, and for each net
    whose weights do not say what it trained on."""
    lines = []
    for name, leak in result.get("leaked_categories", {}).items():
        cats = leak["categories"]
        lines.append(f"WARNING: {name} trained on {len(cats)} of the new side's categories here ({leak['objects']} "
                     f"objects: {', '.join(cats[:8])}{', ...' if len(cats) > 8 else ''}); its new figure leaves "
                     "them out, so it is over fewer objects than the other rows'")
    for name in result.get("unchecked_nets", []):
        lines.append(f"WARNING: {name}'s weights do not list the categories it trained on "
                     "(graspgen.train_categories): whether its new categories are new to it cannot be checked")
    return lines
