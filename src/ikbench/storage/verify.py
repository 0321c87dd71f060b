"""``ikbench verify``: every recorded digest and Parquet page checksum of a results folder.

:func:`verify_folder` walks a folder (``results/`` by default): each digest record
``<file>.sha256`` must have its file, with that SHA-256; each Parquet file must have a digest
record and decode with pyarrow's ``page_checksum_verification`` (every page's CRC-32 and every
column, not only the footer the DAG-build check reads). Files set aside by the workflow
(``*.damaged``) are listed apart: they are no longer results. Temporary files of a killed
writer (``.<name>.XXXX.parquet``) are skipped.

A results folder may come from a stranger, so only regular files inside it are opened: a
symbolic link that leads out of the folder (to a file or a folder) is reported as damaged and
not followed, a FIFO, device or socket among the recorded files as damaged and not opened, and
a sidecar whose line names another file than its own (``../../etc/passwd``, which
``sha256sum -c`` would open) as damaged (:func:`ikbench.storage.digests.recorded_digest`).
"""

from __future__ import annotations

import os
import stat
from dataclasses import dataclass, field
from pathlib import Path

from ikbench.storage import digests
from ikbench.storage.integrity import DAMAGED_SUFFIX
from ikbench.storage.parquet_read import DamagedFileError, read_arrow
from ikbench.untrusted import file_kind, is_within, os_reason

__all__ = ["Finding", "Report", "verify_folder", "report_lines"]


@dataclass(frozen=True)
class Finding:
    """One problem: ``kind`` "damaged" or "missing", the file's path and what was found."""

    kind: str
    path: str
    problem: str


@dataclass
class Report:
    """What :func:`verify_folder` found: files checked (digest records, Parquet files decoded),
    the problems and the files set aside earlier."""

    digests: int = 0
    parquet: int = 0
    findings: list[Finding] = field(default_factory=list)
    set_aside: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.findings

    @property
    def empty(self) -> bool:
        """Nothing was found to check: no digest record, Parquet file, problem or file set
        aside (not a results folder)."""
        return not (self.digests or self.parquet or self.findings or self.set_aside)


def _files(folder: Path) -> tuple[list[Path], list[Path]]:
    """(every file under folder, sorted, without the temporary files of atomic writes; every
    symbolic link to a folder, which os.walk lists but does not enter)."""
    files, linked_folders = [], []
    for top, folders, names in os.walk(folder):
        files += [Path(top) / name for name in names if not name.startswith(".")]
        linked_folders += [Path(top) / f for f in folders if os.path.islink(Path(top) / f)]
    return sorted(files), sorted(linked_folders)


def _entry_problem(path: Path, folder: Path) -> str | None:
    """Why the entry ``path`` is not opened (a symbolic link out of ``folder``, not a regular
    file), or None."""
    if os.path.islink(path) and not is_within(path, folder):
        return "a symbolic link out of the folder (not followed)"
    try:
        mode = path.stat().st_mode
    except OSError as exc:
        return f"unreadable ({os_reason(exc)})"
    if not stat.S_ISREG(mode):
        return f"{file_kind(mode)}, not a regular file (not opened)"
    return None


def verify_folder(folder: str | os.PathLike) -> Report:
    """Check every digest record and Parquet file under ``folder`` (see the module docstring).
    FileNotFoundError when the folder does not exist."""
    folder = Path(folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"no results folder {folder}")
    report = Report()
    files, linked_folders = _files(folder)
    present = set(files)
    for path in linked_folders:
        if not is_within(path, folder):
            report.findings.append(Finding("damaged", str(path), "a symbolic link to a folder "
                                           "out of the folder (not followed)"))  # fmt: skip
    for path in files:
        name = path.name
        if name.endswith(DAMAGED_SUFFIX):
            report.set_aside.append(str(path))
            continue
        recorded = name.endswith(digests.DIGEST_SUFFIX) or path.suffix == ".parquet"
        refused = _entry_problem(path, folder) if recorded else None
        if refused:
            report.findings.append(Finding("damaged", str(path), refused))
        elif name.endswith(digests.DIGEST_SUFFIX):
            report.digests += 1
            target = path.with_name(name.removesuffix(digests.DIGEST_SUFFIX))
            if target not in present:
                report.findings.append(
                    Finding("missing", str(target), f"its digest is recorded in {name}")
                )
            elif target.suffix != ".parquet":
                problem = _entry_problem(target, folder) or digests.digest_problem(target)
                if problem:
                    report.findings.append(Finding("damaged", str(target), problem))
        elif path.suffix == ".parquet":
            report.parquet += 1
            problem = _parquet_problem(path, folder)
            if problem:
                report.findings.append(Finding("damaged", str(path), problem))
    return report


def _parquet_problem(path: Path, folder: Path) -> str | None:
    """Digest record (required, inside the folder) and full decode with page checksums of one
    Parquet file."""
    sidecar = digests.digest_path(path)
    if not os.path.lexists(sidecar):
        return f"no recorded digest ({sidecar.name} is missing)"
    refused = _entry_problem(sidecar, folder)
    if refused:
        return f"its digest record {sidecar.name} is not read: {refused}"
    try:
        read_arrow(path)
    except DamagedFileError as exc:
        return exc.problem
    return None


def report_lines(folder: str | os.PathLike, report: Report) -> list[str]:
    """The command's output: one line per problem and per file set aside, then a summary."""
    lines = [f"{f.kind} {f.path}: {f.problem}" for f in report.findings]
    lines += [f"set aside earlier (not a result): {p}" for p in report.set_aside]
    verdict = "all good" if report.ok else f"{len(report.findings)} damaged or missing"
    lines.append(
        f"{folder}: {report.digests} digest records and {report.parquet} Parquet files "
        f"checked; {verdict}"
    )
    return lines
