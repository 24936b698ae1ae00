"""The certificate of each verdict cell, one JSON file per cell beside the study's results.

A study writing `results/example.nc` keeps its certificates in `results/example.certificates/`,
one `cell-l{l}-m{m}-s{s}-a{a}.json` per solved cell whose solution has a strategy or an evader
certificate (the `kpdyn.persistence` format, so `kpdyn check FILE` re-verifies it). The worker
that solved the cell writes the file (a temporary file, then a rename) and its record names it,
relative to the results' folder, as `"certificate"`.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import KpdynError
from .spec import Study, StudyError

__all__ = ["certificate_dir", "cell_file", "prepare", "write", "read"]


def certificate_dir(study: Study) -> Path:
    """The folder of the cell certificates: `<output stem>.certificates` beside `study.output`."""
    return study.output.with_name(study.output.stem + ".certificates")


def cell_file(key) -> str:
    """The file name of verdict cell `key = ("verdict", l, m, s, a)`."""
    _, l, m, s, a = key
    return f"cell-l{l}-m{m}-s{s}-a{a}.json"


def prepare(study: Study, *, fresh: bool) -> Path:
    """Create the certificate folder (absolute path returned); `fresh` removes the cell files of an
    earlier sweep, which a new journal no longer names."""
    folder = certificate_dir(study).resolve()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        if fresh:
            for old in folder.glob("cell-l*-m*-s*-a*.json"):
                old.unlink()
    except OSError as exc:
        raise StudyError(f"cannot create the certificate folder {str(folder)!r} (beside study.output = "
                         f"{str(study.output)!r}): {exc.strerror or exc}") from None
    return folder


def write(folder: Path, key, solution) -> str | None:
    """Save `solution` as the certificate of cell `key` in `folder`, atomically; returns the name
    recorded (`<folder name>/<cell file>`), or None when the solution certifies nothing."""
    from ..persistence import dumps

    if solution.strategy is None and solution.evader_certificate is None:
        return None
    folder = Path(folder)
    path = folder / cell_file(key)
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")  # two workers never share a temporary file
    try:
        tmp.write_text(dumps(solution))
        os.replace(tmp, path)
    except OSError as exc:
        raise StudyError(f"cannot write the cell certificate {str(path)!r}: {exc.strerror or exc}") from None
    return f"{folder.name}/{path.name}"


def read(study: Study, name: str):
    """The `Solution` saved as `name` (a record's `"certificate"`), or None when the file is missing
    or unreadable: such a cell is simply not a source of the monotone closure."""
    from ..persistence import read as read_document

    try:
        document = read_document(study.output.parent / name)
    except (KpdynError, OSError):
        return None
    return document.value if document.kind == "solution" else None
