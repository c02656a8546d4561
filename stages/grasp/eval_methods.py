"""The methods the grasp evaluation scores (:mod:`stages.grasp.evaluation`): each gives ONE grasp for
each object of a scene, the object given.

- a **net** (any safetensors with a NetSpec): the best grasp of its quality map inside the object's mask,
  on a crop around the object, decoded with the grasp stage's ``grasp.net`` settings (smoothing, peak
  averaging, jaw rule: :meth:`stages.grasp.NetParams.predictor`); named after its file;
- ``<net>+filter``, given the filter settings: the net as the pipeline labels with it, the grasp stage's
  ``grasp.net.per_part`` peaks on each part (part targets, as the grasp stage asks), then the filter
  stage's T~ and cleaning on the row's masks; it offers the object's best-T~ positive
  (:func:`best_label`, the labeller's rule), so it scores the grasp a training repository reads first
  from shards this net labelled. The net proposes, the filter vetoes: it scores the labels, not the net
  alone;
- ``min_area_rect``: across the short side of the object mask's minimum-area rectangle, at its centre
  (:func:`stages.grasp.baselines.min_area_rect_grasp`);
- ``antipodal``: the antipodal proposer as the grasp stage runs it (its generators, ``grasp.antipodal``),
  its first candidate on the object's most graspable part with one, unfiltered;
- ``labeller``: the pipeline's antipodal labeller in full: that proposer, then the filter stage's T~ and
  cleaning (``filter``) on the true masks; with the evaluation run's params (antipodal grasp backend,
  renderer masks) these are exactly the grasps in its shards;
- ``ceiling``: a second draw of the teacher itself, with generators independent of the first
  (stream :data:`CEILING_STREAM`), scored against the first: what a perfect labeller of the teacher's
  family scores, since the teacher is a random sample of good grasps and a valid grasp between two of
  its samples is a miss. It is drawn at each teacher density with that density's settings.

Which of its grasps a labeller offers (:func:`best_label`): the object's positive with the highest T~,
over all its parts, the first in candidate order on a tie. It is the first row of the object's
``grasp_label_positive`` file in the Grasp-Anything export, the grasp a training repository reads first.
An object the labeller gives no positive has no grasp: a miss, and counted (``no_grasp``).

The nets report confidence (the peak's quality), which picks the scene-level grasp; the others have
none, and their scene-level grasp is that of the largest object.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline.ids import rng_for
from stages.grasp.antipodal import AntipodalParams, propose
from stages.grasp.baselines import min_area_rect_grasp
from stages.grasp.teacher import SceneTargets, TargetObject, scene_targets

# A method: (scene) -> per object of the scene, (best grasp (5,) or None, confidence or None)
Method = Callable[[SceneTargets], list[tuple[np.ndarray | None, float | None]]]

LABELLER = "labeller"
_KEYS = ("object_index", "part_index", "cx", "cy", "w", "h", "theta")
FILTERED = "+filter"  # suffix of a net's row as the pipeline labels with it: its part peaks, then the filter
CEILING = "ceiling"
CEILING_STREAM = "teacher_redraw"  # the second teacher draw's generators: rng_for(seed, id, this, object, part)
GRASP_STREAM = "grasp"  # the grasp stage's generators (its stage name)
BASELINES = ("min_area_rect", "antipodal", LABELLER, CEILING)


def net_method(predictor) -> Method:
    def run(scene: SceneTargets):
        preds = predictor.predict(scene.image, scene.depth_mm, [o.target() for o in scene.objects], k=1)
        return [(r[0], float(s[0])) if len(r) else (None, None) for r, s in preds]

    return run


def net_labeller_method(predictor, per_part: int, filter_config) -> Method:
    """The net as the pipeline labels with it (module doc, ``<net>+filter``): ``per_part`` peaks on each part
    of each object, scored by the filter (``filter_config``) on ``scene.masks``; each object offers its
    best-T~ positive (none: no grasp), with the net's quality for that grasp as the confidence."""
    from stages.filter import score_grasps

    def run(scene: SceneTargets):
        keys, targets = [], []
        for o in scene.objects:
            for p in o.parts:
                keys.append((o.object_index, p.part_index))
                targets.append(o.target(p))
        preds = predictor.predict(scene.image, scene.depth_mm, targets, k=per_part) if targets else []
        candidates, quality = [], []
        for (i, j), (rects, scores) in zip(keys, preds):
            for r, q in zip(np.asarray(rects, np.float64).tolist(), np.asarray(scores, np.float64).tolist()):
                candidates.append(dict(zip(("cx", "cy", "w", "h", "theta"), r), object_index=i, part_index=j))
                quality.append(q)
        scored, _ = score_grasps(candidates, scene.masks, filter_config.boundary, filter_config)
        left = iter(range(len(candidates)))  # scored rows are the candidates in order, less those it left out
        best: dict[int, tuple[float, np.ndarray, float]] = {}  # object -> (T~, grasp, the net's quality)
        for g in scored:
            n = next(k for k in left if all(candidates[k][c] == g[c] for c in _KEYS))
            i = g["object_index"]
            if g["positive"] and (i not in best or g["torque"] > best[i][0]):
                best[i] = (g["torque"], np.array([g[c] for c in _KEYS[2:]]), quality[n])
        return [(best[o.object_index][1], best[o.object_index][2]) if o.object_index in best else (None, None)
                for o in scene.objects]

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
                g, _ = propose(p.mask, antipodal, rng_for(seed, scene.id, GRASP_STREAM, o.object_index, p.part_index))
                if len(g):
                    best = g[0]
                    break
            out.append((best, None))
        return out

    return run


@dataclass(frozen=True)
class LabelDraw:
    """A labeller of the teacher's family scored as a method: :func:`stages.grasp.teacher.scene_targets`
    on the whole shard row (every object's mask takes part in the cleaning) under generator stream
    ``stream``, with ``antipodal`` settings, or with each teacher density's own settings when None (the
    ceiling); the evaluation offers :func:`best_label` of each object."""

    stream: str
    antipodal: AntipodalParams | None = None

    def settings(self, teacher: AntipodalParams) -> AntipodalParams:
        return self.antipodal if self.antipodal is not None else teacher


def draw_labels(draw: LabelDraw, row: dict, seed: int, teacher: AntipodalParams, filter_config) -> list:
    """:func:`best_label` of every object of a shard row (in the row's order) from one draw of ``draw``
    against a teacher with settings ``teacher``."""
    drawn = scene_targets(row, seed, draw.settings(teacher), filter_config, with_image=False, stream=draw.stream)
    return [best_label(o) for o in drawn.objects]


def best_label(obj: TargetObject) -> np.ndarray | None:
    """The object's positive grasp with the highest T~ over all its parts (parts in the row's order,
    each in candidate order; the first on a tie), or None when it has none: (5,) float64."""
    rows = [(p.teacher, p.torque) for p in obj.parts if len(p.teacher)]
    if not rows:
        return None
    grasps = np.concatenate([g for g, _ in rows])
    torque = np.concatenate([t for _, t in rows])
    return grasps[int(np.argmax(torque))]


def method_names(weights: Iterable[str | Path], baselines: bool = True, filtered: bool = False) -> list[str]:
    """The methods' names in their order: one a weights file (its stem), with ``filtered`` followed by its
    ``<stem>+filter`` row, then :data:`BASELINES`. ValueError when two share a name."""
    names = [n for w in weights for n in ((Path(w).stem, Path(w).stem + FILTERED) if filtered else (Path(w).stem,))]
    names += list(BASELINES) if baselines else []
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ValueError(f"two methods would be named {', '.join(twice)}: rename a weights file")
    return names


def load_methods(weights: Iterable[str | Path], grasp_config, seed: int, baselines: bool = True,
                 filter_config=None) -> dict[str, Method | LabelDraw]:
    """Methods for the evaluation, named by :func:`method_names`: each weights file as the grasp stage
    would run it (``grasp_config.net``'s decode and jaw settings), and with ``filter_config`` also as the
    pipeline labels with it (its ``+filter`` row); then, with ``baselines``, the two baselines, the
    labeller and the ceiling (``grasp_config.antipodal``: the grasp stage's proposer)."""
    from graspnet.weights import load_net

    weights = [Path(w) for w in weights]
    method_names(weights, baselines, filter_config is not None)  # refuses two rows of one name
    methods: dict[str, Method | LabelDraw] = {}
    for w in weights:
        net, spec = load_net(w)
        predictor = grasp_config.net.predictor(net, spec)
        methods[w.stem] = net_method(predictor)
        if filter_config is not None:
            methods[w.stem + FILTERED] = net_labeller_method(predictor, grasp_config.net.per_part, filter_config)
    if baselines:
        a = grasp_config.antipodal
        methods["min_area_rect"] = min_area_rect_method(a)
        methods["antipodal"] = antipodal_method(a, seed)
        methods[LABELLER] = LabelDraw(GRASP_STREAM, a)
        methods[CEILING] = LabelDraw(CEILING_STREAM)
    return methods


def net_categories(weights: Iterable[str | Path]) -> dict[str, frozenset[str] | None]:
    """{method name: the LVIS categories its weights trained on, or None when the file does not say}
    (``graspgen.train_categories``, :mod:`graspnet.header`)."""
    from graspnet.header import train_categories

    out = {}
    for w in map(Path, weights):
        out[w.stem] = out[w.stem + FILTERED] = train_categories(w)
    return out
