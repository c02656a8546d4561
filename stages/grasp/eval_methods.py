"""The methods the grasp evaluation scores (:mod:`stages.grasp.evaluation`): each gives ONE grasp for
each object of a scene, the object given.

- a **net** (any safetensors with a NetSpec): the best grasp of its quality map inside the object's mask,
  on a crop around the object, decoded with the grasp stage's ``grasp.net`` settings (smoothing, peak
  averaging, jaw rule: :meth:`stages.grasp.NetParams.predictor`); named after its file;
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
CEILING = "ceiling"
CEILING_STREAM = "teacher_redraw"  # the second teacher draw's generators: rng_for(seed, id, this, object, part)
GRASP_STREAM = "grasp"  # the grasp stage's generators (its stage name)
BASELINES = ("min_area_rect", "antipodal", LABELLER, CEILING)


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


def method_names(weights: Iterable[str | Path], baselines: bool = True) -> list[str]:
    """The methods' names in their order: one a weights file (its stem), then :data:`BASELINES`.
    ValueError when two share a name."""
    names = [Path(w).stem for w in weights] + (list(BASELINES) if baselines else [])
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ValueError(f"two methods would be named {', '.join(twice)}: rename a weights file")
    return names


def load_methods(weights: Iterable[str | Path], grasp_config, seed: int,
                 baselines: bool = True) -> dict[str, Method | LabelDraw]:
    """Methods for the evaluation, named by :func:`method_names`: each weights file as the grasp stage
    would run it (``grasp_config.net``'s decode and jaw settings), then, with ``baselines``, the two
    baselines, the labeller and the ceiling (``grasp_config.antipodal``: the grasp stage's proposer)."""
    from graspnet.weights import load_net

    weights = [Path(w) for w in weights]
    names = method_names(weights, baselines)
    methods: dict[str, Method | LabelDraw] = {}
    for name, w in zip(names, weights):
        net, spec = load_net(w)
        methods[name] = net_method(grasp_config.net.predictor(net, spec))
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

    weights = [Path(w) for w in weights]
    return {name: train_categories(w) for name, w in zip(method_names(weights, False), weights)}
