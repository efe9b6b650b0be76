"""SemiRail's engine: physics, studies and project files. Never imports Qt or app/."""

__version__ = "0.3.0"  # 0.2: the controller samples between steps; 0.3: MR substeps from the relaxation's cell bound, the inverse model with fused multiply-adds (controlled results changed)

from core._kernel_cache import use_source_keyed_cache as _use_source_keyed_cache

_use_source_keyed_cache()  # before any kernel is decorated: a cache that follows every kernel source
