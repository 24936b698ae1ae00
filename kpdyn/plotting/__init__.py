"""Figures (matplotlib, imported only inside these modules). Every function takes computed
results and an optional `ax`, and returns what it drew on."""

from . import curves, figures, regions_map
from .curves import *  # noqa: F401,F403
from .figures import *  # noqa: F401,F403
from .regions_map import *  # noqa: F401,F403

__all__ = list(curves.__all__) + list(figures.__all__) + list(regions_map.__all__)
