"""The evaluation's result as the table ``eval-grasps`` prints (:func:`format_table`).

One block per teacher density: a row per method with base, new, H and scene-level success, each with
its 95% interval; then, under the headline density, what the ceiling and labeller rows are, what each
net trained on, and the per-category figures that have enough objects to say something.
"""

from __future__ import annotations

from stages.grasp.eval_methods import CEILING, LABELLER


def _cell(m: dict, key: str) -> str:
    v, ci = m.get(key), m.get(f"{key}_ci")
    if v is None:
        return f"{'-':^20s}"
    return f"{v:.3f} [{ci[0]:.3f}, {ci[1]:.3f}]" if ci else f"{v:.3f}{'':15s}"


def _notes(result: dict, methods: dict) -> list[str]:
    lines = ["  [95% intervals]: Wilson for base, new and scene; H by the delta method over base and new"]
    if CEILING in methods:
        lines.append(f"  {CEILING}: a second teacher draw ({result.get('ceiling_stream')} generators), its best-T~ "
                     "positive an object, scored against the first: what a labeller of the teacher's family scores")
    if LABELLER in methods:
        lines.append(f"  {LABELLER}: the pipeline's labels (antipodal proposer + T~ + cleaning), its best-T~ positive "
                     f"an object; none for {methods[LABELLER]['no_grasp']} objects (misses)")
    for name, m in methods.items():
        check = m.get("train_categories")
        if check is None:
            continue
        if not check["known"]:
            lines.append(f"  {name}: its weights do not say what it trained on: new is over every new-side "
                         "object, unchecked")
        elif check["leaked_categories"]:
            lines.append(f"  {name}: trained on {check['categories']} categories, {len(check['leaked_categories'])} "
                         f"of them on the new side here ({check['leaked_objects']} objects): new leaves them out "
                         f"(with them: {check['new_with_leaked']:.3f} on {check['new_with_leaked_objects']})")
        else:
            lines.append(f"  {name}: trained on {check['categories']} categories, none on the new side here: new "
                         "is over categories it never trained on")
    return lines


def _categories(result: dict, methods: dict) -> list[str]:
    k = result.get("min_category_objects")
    lines = []
    for name, m in methods.items():
        worst = sorted((v["success"], c, v) for c, v in m["by_category"].items() if v["split"] == "new")[:3]
        if worst:
            lines.append(f"  {name}: weakest new categories (>= {k} objects): " + ", ".join(
                f"{c} {v['success']:.2f} [{v['ci'][0]:.2f}, {v['ci'][1]:.2f}] of {v['objects']}" for _, c, v in worst))
    if methods:
        left = next(iter(methods.values()))["categories_left_out"]
        lines.append(f"  per-category figures need >= {k} objects: {left['base']['categories']} base and "
                     f"{left['new']['categories']} new categories have fewer ({left['base']['objects']} and "
                     f"{left['new']['objects']} objects) and are not shown")
    return lines


def format_table(result: dict) -> str:
    """The result as fixed-width tables (base, new, H, scene-level, each with its interval), one per
    teacher density, and the notes that say what the rows are."""
    lines = []
    for d, r in result["by_teacher"].items():
        headline = int(d) == result["teacher_per_part"]
        lines.append(f"teacher: {d} antipodal candidates per part, cleaned" + (" (headline)" if headline else ""))
        lines.append(f"  {'method':22s} " + " ".join(f"{k:^20s}" for k in ("base", "new", "H", "scene")))
        for name, m in r["methods"].items():
            lines.append(f"  {name:22s} " + " ".join(_cell(m, k) for k in ("base", "new", "H", "scene")))
        c = r["objects"]
        lines.append(f"  ({c['images']} images; {c['base']} base and {c['new']} new objects with teacher grasps; "
                     f"{c['no_teacher']} objects without one left out)")
        if headline:
            lines += _notes(result, r["methods"]) + _categories(result, r["methods"])
    return "\n".join(lines)
