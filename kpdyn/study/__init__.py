"""Script-driven studies: TOML study files, sweeps (local pool or Dask), results as netCDF."""

from .results import open_results
from .runner import run
from .spec import Study, StudyError, load, parse

__all__ = ["Study", "StudyError", "load", "parse", "run", "open_results"]
