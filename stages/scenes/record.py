"""The scene record every backend hands on, and what later stages rely on in it.

:class:`SceneError` is a backend's (or the reply checker's) refusal of one sample, with a reason code;
:func:`validate_scene` is the last check of every record, from any backend; :data:`MAX_OBJECTS` bounds a
scene's objects. The package re-exports all three (``from stages.scenes import SceneError``).
"""

from __future__ import annotations

from typing import Any

__all__ = ["MAX_OBJECTS", "SceneError", "validate_scene"]

MAX_OBJECTS = 10  # the Grasp-Anything layout indexes objects with one digit


class SceneError(ValueError):
    """A backend could not produce a usable scene for one sample (reason code + detail)."""

    def __init__(self, reason: str, detail: str):
        super().__init__(f"{reason}: {detail}")
        self.reason = reason
        self.detail = detail


def validate_scene(scene: dict[str, Any]) -> str | None:
    """Why a scene record is unusable, or None. Checks what later stages rely on."""
    desc = scene.get("description")
    if not isinstance(desc, str) or not desc.strip():
        return "empty description"
    objects = scene.get("objects") or []
    if not objects:
        return "no objects"
    if len(objects) > MAX_OBJECTS:
        return f"{len(objects)} objects (at most {MAX_OBJECTS})"
    names = []
    for i, obj in enumerate(objects):
        if not obj.get("name"):
            return f"object {i} has no name"
        parts = obj.get("parts") or []
        if not parts:
            return f"object {i} ({obj['name']}) has no parts"
        if len(set(parts)) != len(parts):
            return f"object {i} ({obj['name']}) repeats a part: {parts}"
        names.append(obj["phrase"] or obj["name"])
    if len(set(names)) != len(names):
        return f"two objects share a phrase, instructions would be ambiguous: {names}"
    instructions = scene.get("instructions") or []
    if not instructions:
        return "no grasp instructions"
    for ins in instructions:
        j = ins.get("object_index")
        if not isinstance(j, int) or not 0 <= j < len(objects):
            return f"instruction {ins.get('text')!r} targets object {j}, scene has {len(objects)}"
        if ins.get("part") not in objects[j]["parts"]:
            return f"instruction {ins.get('text')!r} targets part {ins.get('part')!r} not in {objects[j]['parts']}"
        if ins.get("level") not in ("object", "part"):
            return f"instruction level {ins.get('level')!r}"
    return None
