"""Results folders from strangers (issue 33): ``ikbench verify`` opens only regular files
inside the folder (a FIFO or a link to /dev/zero with a sidecar used to hang it; a link out
of the folder had its target's digest printed), a sidecar line naming another path is damage,
and a write that fails leaves no digest without its file."""

from __future__ import annotations

import hashlib
import io
import os
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pytest

from hostile import SECRET, deadline, fifo
from ikbench.storage import atomic, digests
from ikbench.storage.atomic import write_frame
from ikbench.storage.verify import report_lines, verify_folder

FRAME = pd.DataFrame({"solver": ["PSO", "GWO"], "time_s": [0.25, 1.5]})


def _verify(folder: Path) -> list[str]:
    with deadline(30):
        return report_lines(folder, verify_folder(folder))


def _sidecar(path: Path, name: str | None = None, data: bytes = b"") -> None:
    digest = hashlib.sha256(data).hexdigest()
    Path(f"{path}.sha256").write_text(f"{digest}  {name or path.name}\n")


@pytest.fixture
def folders(tmp_path):
    """(a results folder with one good Parquet file, a folder beside it with a secret)."""
    results, outside = tmp_path / "results", tmp_path / "outside"
    outside.mkdir()
    (outside / "secret.txt").write_text(SECRET)
    write_frame(FRAME, results / "good.parquet")
    return results, outside


def test_a_fifo_and_a_link_to_dev_zero_with_sidecars_are_damaged_not_opened(folders):
    results, _ = folders
    fifo(results / "pipe.parquet")
    _sidecar(results / "pipe.parquet")
    fifo(results / "log.txt")
    _sidecar(results / "log.txt")
    os.symlink("/dev/zero", results / "zero.parquet")
    _sidecar(results / "zero.parquet")
    lines = _verify(results)
    assert lines == [
        f"damaged {results}/log.txt: a FIFO (named pipe), not a regular file (not opened)",
        f"damaged {results}/pipe.parquet: a FIFO (named pipe), not a regular file (not opened)",
        f"damaged {results}/zero.parquet: a symbolic link out of the folder (not followed)",
        f"{results}: 4 digest records and 1 Parquet files checked; 3 damaged or missing",
    ]


def test_links_out_of_the_folder_are_damaged_and_their_targets_never_read(folders):
    """A file link, a folder link and a sidecar link out of the folder; the outside targets
    are FIFOs where a read would block (the deadline fails the test), or hold the secret."""
    results, outside = folders
    os.symlink(outside / "secret.txt", results / "copied.parquet")
    _sidecar(results / "copied.parquet", data=SECRET.encode())
    os.symlink(outside, results / "elsewhere")
    write_frame(FRAME, results / "odd.parquet")
    os.unlink(f"{results}/odd.parquet.sha256")
    os.symlink(fifo(outside / "sidecar"), f"{results}/odd.parquet.sha256")
    lines = _verify(results)
    assert lines == [
        f"damaged {results}/elsewhere: a symbolic link to a folder out of the folder (not "
        "followed)",
        f"damaged {results}/copied.parquet: a symbolic link out of the folder (not followed)",
        f"damaged {results}/odd.parquet: its digest record odd.parquet.sha256 is not read: a "
        "symbolic link out of the folder (not followed)",
        f"damaged {results}/odd.parquet.sha256: a symbolic link out of the folder (not followed)",
        f"{results}: 2 digest records and 2 Parquet files checked; 4 damaged or missing",
    ]
    assert not any(hashlib.sha256(SECRET.encode()).hexdigest()[:12] in line for line in lines)


def test_a_link_inside_the_folder_is_checked_through_its_target(folders):
    results, _ = folders
    os.symlink(results / "good.parquet", results / "alias.parquet")
    os.symlink(results / "good.parquet.sha256", results / "alias.parquet.sha256")
    lines = _verify(results)
    assert lines[-1].endswith("2 digest records and 2 Parquet files checked; 1 damaged or missing")
    assert lines[0].startswith(f"damaged {results}/alias.parquet: digest record ")
    assert "names the file 'good.parquet', not 'alias.parquet'" in lines[0]


def test_a_sidecar_naming_another_path_is_damage(folders):
    """sha256sum -c would open ../../etc/passwd: the digest is that of the good file, but the
    line names another file, so the record is not the file's."""
    results, _ = folders
    line = (results / "good.parquet.sha256").read_text().replace("good.parquet", "../../x")
    (results / "good.parquet.sha256").write_text(line)
    lines = _verify(results)
    assert lines[0] == (
        f"damaged {results}/good.parquet: digest record {results}/good.parquet.sha256 names the "
        "file '../../x', not 'good.parquet' (a sidecar records its own file only)"
    )
    assert lines[-1].endswith("; 1 damaged or missing")


def test_a_huge_sidecar_is_not_read_whole(folders):
    results, _ = folders
    (results / "good.parquet.sha256").write_bytes(b"0" * (digests.MAX_SIDECAR_BYTES + 1))
    lines = _verify(results)
    assert lines[0].endswith("good.parquet.sha256: the digest record is larger than the limit of "
                             "4 KiB")  # fmt: skip


def test_a_parquet_write_to_a_directory_writes_nothing(tmp_path):
    target = tmp_path / "answers.parquet"
    target.mkdir()
    table = pa.Table.from_pandas(FRAME)
    with pytest.raises(IsADirectoryError, match="is a directory, not a file to write"):
        atomic.write_arrow(table, target)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["answers.parquet"]


def test_a_failed_rename_takes_its_new_digest_away(tmp_path, monkeypatch):
    """The digest is placed before the file; when the file's rename fails the digest goes
    too (no sidecar without its file), and nothing else is left behind."""
    table = pa.Table.from_pandas(FRAME)
    target = tmp_path / "t.parquet"
    replace = os.replace

    def failing(src, dst):
        if Path(dst) == target:
            raise OSError(28, "No space left on device")
        return replace(src, dst)

    monkeypatch.setattr(atomic.os, "replace", failing)
    with pytest.raises(OSError, match="No space left"):
        atomic.write_arrow(table, target)
    assert list(tmp_path.iterdir()) == []
    monkeypatch.setattr(atomic.os, "replace", replace)
    atomic.write_arrow(table, target)
    assert digests.digest_problem(target) is None
    assert io.BytesIO(target.read_bytes()).read(4) == b"PAR1"
