"""Name-keyed backend registries with lazy imports.

A registry maps a backend name to a factory ``(config) -> backend`` (a stage may pass its factories more
than its config: they then all take the same extra arguments). Factories import their heavy
dependencies inside, so importing a stage never imports torch or diffusers; a missing dependency fails
when the backend is built (at stage start), not halfway through a run.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


class UnknownBackendError(ValueError):
    pass


class Registry:
    def __init__(self, stage: str):
        self.stage = stage
        self._factories: dict[str, Callable[[Any], Any]] = {}

    def register(self, name: str) -> Callable[[Callable[[Any], Any]], Callable[[Any], Any]]:
        def deco(factory: Callable[[Any], Any]) -> Callable[[Any], Any]:
            if name in self._factories:
                raise ValueError(f"{self.stage}: backend '{name}' registered twice")
            self._factories[name] = factory
            return factory

        return deco

    def names(self) -> list[str]:
        return sorted(self._factories)

    def check(self, name: str) -> None:
        if name not in self._factories:
            raise UnknownBackendError(
                f"{self.stage}: unknown backend '{name}' (available: {', '.join(self.names()) or 'none'})"
            )

    def create(self, name: str, config: Any, *context: Any) -> Any:
        """The backend ``name`` built from the stage's config (and whatever else the stage's factories all
        take, in ``context``: the scenes stage passes the split section)."""
        self.check(name)
        return self._factories[name](config, *context)
