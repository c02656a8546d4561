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

Methods:

- a net (any safetensors with a NetSpec): the best grasp of its quality map inside the object's mask,
  on a crop around the object (:class:`graspnet.predict.NetPredictor`);
- ``min_area_rect``: across the short side of the object mask's minimum-area rectangle, at its centre
  (:func:`stages.grasp.baselines.min_area_rect_grasp`); no confidence, so its scene-level grasp is that of
  the largest object;
- ``antipodal``: the antipodal proposer as the grasp stage runs it (the stage's generators, not the
  teacher's), its first candidate on the object's most graspable part with one; scene level as above.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline.ids import rng_for
from stages.grasp.antipodal import AntipodalParams, propose
from stages.grasp.baselines import min_area_rect_grasp
from stages.grasp.metric import grasp_success, harmonic_mean
from stages.grasp.teacher import SceneTargets, scene_targets

# A method: (scene) -> per object of the scene, (best grasp (5,) or None, confidence or None)
Method = Callable[[SceneTargets], list[tuple[np.ndarray | None, float | None]]]


def net_method(predictor) -> Method:
    def run(scene: SceneTargets):
        preds = predictor.predict(scene.image, scene.depth_mm, [o.target() for o in scene.objects], k=1)
        return [(r[0], float(s[0])) if len(r) else (None, None) for r, s in preds]

    return run


def min_area_rect_method(antipodal: AntipodalParams) -> Method:
    def run(scene: SceneTargets):
        return [(min_area_rect_grasp(o.mask, antipodal.opening_margin, antipodal.opening_pad, antipodal.jaw_ratio,
                                     antipodal.min_jaw, antipodal.max_jaw), None) for o in scene.objects]

    return run


def antipodal_method(antipodal: AntipodalParams, seed: int) -> Method:
    def run(scene: SceneTargets):
        out = []
        for o in scene.objects:
            best = None
            for p in o.parts:  # most graspable first
                g, _ = propose(p.mask, antipodal, rng_for(seed, scene.id, "grasp", o.object_index, p.part_index))
                if len(g):
                    best = g[0]
                    break
            out.append((best, None))
        return out

    return run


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


@dataclass
class Tallies:
    """The integer counts an evaluation is made of, per teacher density: ``counts[d]`` (rows, images,
    objects, no_teacher, base, new) and ``methods[d][name]`` (``base``, ``new``, ``scene``: a
    :class:`Tally`; ``categories``: {(category, side): Tally}). Tallies of disjoint row sets merge by
    adding (:meth:`merge`), so an evaluation spread over workers gives the figures of one made in one
    pass (:func:`summarize`)."""

    densities: list[int]
    counts: dict
    methods: dict

    @classmethod
    def empty(cls, densities: list[int], names: Iterable[str]) -> Tallies:
        names = list(names)
        return cls(densities,
                   {d: {"rows": 0, "images": 0, "objects": 0, "no_teacher": 0, "base": 0, "new": 0} for d in densities},
                   {d: {m: {"base": Tally(), "new": Tally(), "scene": Tally(), "categories": {}} for m in names}
                    for d in densities})

    def merge(self, other: Tallies) -> Tallies:
        if other.densities != self.densities or other.methods.keys() != self.methods.keys():
            raise ValueError("tallies of different evaluations do not merge")
        for d in self.densities:
            for key, v in other.counts[d].items():
                self.counts[d][key] += v
            for name, t in other.methods[d].items():
                mine = self.methods[d][name]
                for key in ("base", "new", "scene"):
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


def tally(rows: Iterable[dict], methods: dict[str, Method], seed: int, antipodal: AntipodalParams,
          filter_config, teacher_per_part: Iterable[int | None] = (None,),
          progress: Callable[[int], None] | None = None) -> Tallies:
    """Score every method on ``rows`` against teachers of each density (:func:`evaluate`'s counts).
    Each row is scored on its own (its teacher and the baselines draw from ``rng_for(seed, id, ...)``),
    so the tallies of any partition of the rows merge to those of all of them."""
    densities = densities_of(antipodal, teacher_per_part)
    teachers = {d: dataclasses.replace(antipodal, per_part=d) for d in densities}
    out = Tallies.empty(densities, methods)
    for row in rows:
        scenes = {d: scene_targets(row, seed, teachers[d], filter_config, with_image=(k == 0))
                  for k, d in enumerate(densities)}
        scene = scenes[densities[0]]
        keep = [k for k, o in enumerate(scene.objects) if o.category_split in ("base", "new")]
        scene.objects = [scene.objects[k] for k in keep]
        preds = {name: method(scene) for name, method in methods.items()} if scene.objects else {}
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
            for name, p in preds.items():
                t = out.methods[d][name]
                for o, h, (g, _) in zip(objs, has, p):
                    if h:
                        ok = g is not None and grasp_success(g, o.teacher)
                        t[o.category_split].add(ok)
                        t["categories"].setdefault((o.category, o.category_split), Tally()).add(ok)
                pick = _scene_pick(scene, p)
                t["scene"].add(pick is not None and grasp_success(pick, every))
        if progress:
            progress(1)
    return out


def summarize(tallies: Tallies) -> dict:
    """The success rates of :func:`evaluate` from its counts (merged or not)."""
    by_teacher = {}
    for d in tallies.densities:
        report = {}
        for name, t in tallies.methods[d].items():
            base, new = t["base"].rate, t["new"].rate
            report[name] = {"base": base, "new": new,
                            "H": harmonic_mean(base, new) if base is not None and new is not None else None,
                            "scene": t["scene"].rate, "base_objects": t["base"].n, "new_objects": t["new"].n,
                            "images": t["scene"].n,
                            "by_category": {c: {"split": side, "success": k.rate, "objects": k.n}
                                            for (c, side), k in sorted(t["categories"].items())}}
        by_teacher[str(d)] = {"objects": dict(tallies.counts[d]), "methods": report}
    head = by_teacher[str(tallies.densities[0])]
    return {"teacher_per_part": tallies.densities[0], "objects": head["objects"], "methods": head["methods"],
            "by_teacher": by_teacher}


def evaluate(rows: Iterable[dict], methods: dict[str, Method], seed: int, antipodal: AntipodalParams,
             filter_config, teacher_per_part: Iterable[int | None] = (None,),
             progress: Callable[[int], None] | None = None) -> dict:
    """Success rates per method against teachers of one or more densities.

    ``teacher_per_part``: antipodal candidates per part for the teacher (None: ``antipodal.per_part``,
    the grasp stage's setting); the first is the headline. Each method predicts once per object; each
    density then scores those predictions against its own teacher. Returns
    ``{"teacher_per_part", "objects": counts, "methods": {name: {base, new, H, scene, ..., by_category}},
    "by_teacher": {per_part: {"objects", "methods"}}}``; ``by_category`` gives each LVIS category's
    success and object count, so the categories a method fails on can be read off. The same as
    ``summarize(tally(...))``; the evaluate stage tallies slices of the rows on workers and merges them.
    """
    return summarize(tally(rows, methods, seed, antipodal, filter_config, teacher_per_part, progress))


def format_table(result: dict) -> str:
    """The result as fixed-width tables (base, new, H, scene-level), one per teacher density."""
    def f(v):
        return "   -  " if v is None else f"{v:6.3f}"

    lines = []
    for d, r in result["by_teacher"].items():
        lines.append(f"teacher: {d} antipodal candidates per part, cleaned"
                     + (" (headline)" if int(d) == result["teacher_per_part"] else ""))
        lines.append(f"  {'method':30s} {'base':>6s} {'new':>6s} {'H':>6s} {'scene':>6s}")
        for name, m in r["methods"].items():
            lines.append(f"  {name:30s} {f(m['base'])} {f(m['new'])} {f(m['H'])} {f(m['scene'])}")
        c = r["objects"]
        lines.append(f"  ({c['images']} images; {c['base']} base and {c['new']} new objects with teacher grasps; "
                     f"{c['no_teacher']} objects without one left out)")
        if int(d) == result["teacher_per_part"]:
            for name, m in r["methods"].items():
                worst = sorted((v["success"], c, v["objects"]) for c, v in m["by_category"].items()
                               if v["split"] == "new" and v["objects"] >= 5)[:3]
                if worst:
                    lines.append(f"  {name}: weakest new categories (>= 5 objects): "
                                 + ", ".join(f"{c} {ok:.2f} of {n}" for ok, c, n in worst))
    return "\n".join(lines)
def load_methods(weights: Iterable[str | Path], antipodal: AntipodalParams, seed: int, baselines: bool = True,
                 jaw=None) -> dict[str, Method]:
    """Methods for ``evaluate``: one per weights file (named after it), then the two baselines."""
    from graspnet.predict import JawRule, NetPredictor
    from graspnet.weights import load_net

    jaw = jaw or JawRule(antipodal.jaw_ratio, antipodal.min_jaw, antipodal.max_jaw)
    methods: dict[str, Method] = {}
    for w in weights:
        net, spec = load_net(Path(w))
        methods[Path(w).stem] = net_method(NetPredictor(net, spec, jaw))
    if baselines:
        methods["min_area_rect"] = min_area_rect_method(antipodal)
        methods["antipodal"] = antipodal_method(antipodal, seed)
    return methods
