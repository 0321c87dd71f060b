"""``ikbench verify``: every recorded digest and Parquet page checksum of a results folder.

:func:`verify_folder` walks a folder (``results/`` by default): each digest record
``<file>.sha256`` must have its file, with that SHA-256; each Parquet file must have a digest
record and decode with pyarrow's ``page_checksum_verification`` (every page's CRC-32 and every
column, not only the footer the DAG-build check reads). Files set aside by the workflow
(``*.damaged``) are listed apart: they are no longer results. Temporary files of a killed
writer (``.<name>.XXXX.parquet``) are skipped.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from ikbench.storage import digests
from ikbench.storage.integrity import DAMAGED_SUFFIX
from ikbench.storage.parquet_read import DamagedFileError, read_arrow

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


def _files(folder: Path) -> list[Path]:
    """Every file under folder, sorted, without the temporary files of atomic writes."""
    return sorted(
        Path(top) / name
        for top, _, names in os.walk(folder)
        for name in names
        if not name.startswith(".")
    )


def verify_folder(folder: str | os.PathLike) -> Report:
    """Check every digest record and Parquet file under ``folder`` (see the module docstring).
    FileNotFoundError when the folder does not exist."""
    folder = Path(folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"no results folder {folder}")
    report = Report()
    files = _files(folder)
    present = set(files)
    for path in files:
        name = path.name
        if name.endswith(DAMAGED_SUFFIX):
            report.set_aside.append(str(path))
        elif name.endswith(digests.DIGEST_SUFFIX):
            report.digests += 1
            target = path.with_name(name.removesuffix(digests.DIGEST_SUFFIX))
            if target not in present:
                report.findings.append(
                    Finding("missing", str(target), f"its digest is recorded in {name}")
                )
            elif target.suffix != ".parquet":
                problem = digests.digest_problem(target)
                if problem:
                    report.findings.append(Finding("damaged", str(target), problem))
        elif path.suffix == ".parquet":
            report.parquet += 1
            problem = _parquet_problem(path)
            if problem:
                report.findings.append(Finding("damaged", str(path), problem))
    return report


def _parquet_problem(path: Path) -> str | None:
    """Digest record (required) and full decode with page checksums of one Parquet file."""
    if not digests.digest_path(path).exists():
        return f"no recorded digest ({digests.digest_path(path).name} is missing)"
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
