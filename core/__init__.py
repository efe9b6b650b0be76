"""SemiRail's engine: physics, studies and project files. Never imports Qt or app/."""

__version__ = "0.2.0"  # 0.2: the controller samples between steps (controlled results changed)

from core._kernel_cache import use_source_keyed_cache as _use_source_keyed_cache

_use_source_keyed_cache()  # before any kernel is decorated: a cache that follows every kernel source
