"""Offline procedural renderer: catalog objects drawn as 2-D part silhouettes on a textured table
surface, with exact visible masks. Pure functions, no file I/O; all randomness from the ``rng`` passed in.

    out = render_scene(objects, "a wooden table", catalog, rng=np.random.default_rng(0))

Which file holds what:

- ``geometry.py``: catalog shapes -> polygons in the object frame (cached), the pose convention, and
  rasterising an object at a pose (:func:`raster_local` into a tight crop, :func:`rasterize_object`
  into a frame; the depth model draws the same footprints, :mod:`stages.render.depth`);
- ``texture.py``: noise and textures: the constant noise tables and a scene's view of them
  (:class:`Noise`), colour jitter, and the table-surface backgrounds;
- ``shading.py``: an object's appearance: shadow, edge softness, part seams, per-part materials and
  their shading;
- ``compose.py``: :func:`render_scene` (which objects can be drawn, placement by rejection sampling,
  drawing, global lighting and noise, the masks) and its result :class:`Rendered`; the objects' keys,
  the exactness and occlusion rules are in its docstring.
"""
from __future__ import annotations

from stages.render.procedural.compose import (
    REASON_NO_GEOMETRY, REASON_NO_ROOM, REASON_PART_MISMATCH, Rendered, render_scene,
)
from stages.render.procedural.geometry import object_geometry, raster_local, rasterize_object

__all__ = ["Rendered", "render_scene", "rasterize_object", "object_geometry", "raster_local",
           "REASON_NO_GEOMETRY", "REASON_PART_MISMATCH", "REASON_NO_ROOM"]
