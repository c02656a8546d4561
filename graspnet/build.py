"""The architectures, by the name a :class:`~graspnet.netspec.NetSpec` gives in ``arch``: :data:`ARCHS`.

Each entry names the module under ``graspnet/modeling/`` that holds the net and its ``from_spec(spec)``
(a freshly initialised torch module of that spec), and the grasp stage's backend name that runs it
(``grasp.backend``). Everything that chooses an architecture reads this one table: the spec's check of
``arch``, :meth:`NetSpec.build <graspnet.netspec.NetSpec.build>` (and through it weight loading and
conversion, training and the benchmarks), and the grasp stage's backends (``stages/grasp/__init__.py``
registers one per entry and marks them as model backends).

A new architecture is one file, ``graspnet/modeling/<name>.py`` with the module and ``from_spec``, plus
one line here. The module is imported only when a net is built, so reading a spec (and listing the
pipeline's stages) never imports torch.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass


@dataclass(frozen=True)
class Arch:
    module: str  # the module holding the net and its from_spec(spec)
    backend: str  # the grasp stage's backend that runs such a net (grasp.backend)


ARCHS: dict[str, Arch] = {
    "grconvnet3": Arch("graspnet.modeling.grconvnet", "grconvnet"),
    "ggcnn": Arch("graspnet.modeling.ggcnn", "ggcnn"),
}


def build_net(spec):
    """A freshly initialised torch module of ``spec`` (a :class:`~graspnet.netspec.NetSpec`)."""
    return importlib.import_module(ARCHS[spec.arch].module).from_spec(spec)
