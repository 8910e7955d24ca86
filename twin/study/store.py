"""The results store on disk: what makes a study resumable.

Layout of ``OUT/``::

    manifest.json           study name, fingerprint, case count, whether arms ran
    cases.parquet           the case table (inputs only)
    chunks/part-*.parquet   rows of finished chunks, each written atomically
    results.parquet         the full table, sorted by case (written at the end)
    results.csv             the same, as CSV (missing values empty)

    .lock                   held by the run writing the store

A chunk file appears only once its rows are complete (:func:`twin.io.atomic_output`:
temporary file, then ``os.replace``), so after an interruption every case in ``chunks/``
is finished and is not computed again, and the temporary files of a killed run are
removed by the next one. A store belongs to one study fingerprint
(:attr:`twin.study.spec.Study.fingerprint`, arms included); another study in
the same directory is refused unless the caller restarts it. One run at a time writes a
store: a second one on the same directory is refused while the first holds the lock.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import uuid
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.csv as pa_csv

from ..errors import OutputError, ScenarioError
from ..io import atomic_output, atomic_write_text, dumps_json_indented


class ResultStore:
    """A study's results directory."""

    def __init__(self, root: str | Path):
        self.root = Path(root)
        self.chunks = self.root / "chunks"
        self._lock = None  # the open lock file while this store is being written
        self._cases: dict[Path, set[int]] = {}  # chunk file -> its cases, as read

    # --- manifest ----------------------------------------------------------
    @property
    def manifest_path(self) -> Path:
        return self.root / "manifest.json"

    def manifest(self) -> dict | None:
        """The stored manifest, None if there is none.

        Raises:
            ScenarioError: naming ``--out``: the manifest is damaged (not a JSON object).
        """
        path = self.manifest_path
        if not path.exists() and not path.is_symlink():
            return None
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError) as exc:
            raise self._damaged(path, exc) from None
        if not isinstance(data, dict):
            raise self._damaged(path, ValueError("not a JSON object"))
        return data

    def _damaged(self, path: Path, exc: Exception) -> ScenarioError:
        why = getattr(exc, "strerror", None) or str(exc).splitlines()[0][:200] or type(exc).__name__
        return ScenarioError(
            "--out",
            f"the results store {self.root} is damaged: {path} cannot be read ({why}); "
            "rerun with --restart to start the study over (its stored results are discarded), "
            "or give another --out",
        )

    def open(self, manifest: dict, cases: pd.DataFrame, restart: bool = False) -> None:
        """Create the store, or check that it belongs to this study (``restart`` wipes it).

        Takes the store's lock for as long as this object lives.

        Raises:
            ScenarioError: ``--out`` is not a directory, belongs to another study, or is busy.
        """
        if not restart and self.root.is_dir():
            self._check(manifest)  # a store refused is refused before anything in it is touched
        self._take_lock()
        try:
            old = self._manifest_or_restart(restart)
            foreign = old is not None and old.get("fingerprint") != manifest["fingerprint"]
            if foreign and not restart:
                raise self._foreign(old)
            if restart or foreign:
                self._cases.clear()
                if self.chunks.is_dir() and not self.chunks.is_symlink():
                    shutil.rmtree(self.chunks, ignore_errors=True)
                elif self.chunks.exists() or self.chunks.is_symlink():
                    self.chunks.unlink()
            if not self.chunks.is_dir():
                if self.chunks.exists() or self.chunks.is_symlink():
                    raise self._damaged(self.chunks, ValueError("not a folder"))
                self.chunks.mkdir(parents=True)
            atomic_write_text(self.manifest_path, dumps_json_indented(manifest))
            self._write_parquet(cases.reset_index(), self.root / "cases.parquet")
        except BaseException:
            self.release()
            raise

    def _check(self, manifest: dict) -> None:
        """Refuse, reading only, a damaged store or one of another study."""
        old = self.manifest()
        if old is not None and old.get("fingerprint") != manifest["fingerprint"]:
            raise self._foreign(old)
        if old is not None:
            self.done_cases()  # every chunk readable (and read once: done_cases reuses it)

    def _foreign(self, old: dict) -> ScenarioError:
        return ScenarioError(
            "--out",
            f"{self.root} holds results of another study or of an earlier version of "
            f"this one ({old.get('name')!r}); choose another directory or restart the "
            "study",
        )

    def _manifest_or_restart(self, restart: bool) -> dict | None:
        """The manifest; with ``restart``, a damaged one (even a folder) is removed instead."""
        try:
            return self.manifest()
        except ScenarioError:
            if not restart:
                raise
        path = self.manifest_path
        try:
            if path.is_dir() and not path.is_symlink():
                shutil.rmtree(path)
            else:
                path.unlink()
        except OSError as exc:
            raise OutputError(path, f"cannot remove the damaged manifest: {exc.strerror}",
                              "--out") from None
        return {"fingerprint": None, "name": "(damaged)"}

    def release(self) -> None:
        """Let another run write this store (also done when this object is gone)."""
        if self._lock is not None:
            self._lock.close()
            self._lock = None

    def _take_lock(self) -> None:
        if self.root.exists() and not self.root.is_dir():
            raise ScenarioError("--out", f"{self.root} is a file; give a directory for the results")
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            lock = open(self.root / ".lock", "a+", encoding="utf-8")  # noqa: SIM115 (held open)
        except OSError as exc:
            raise OutputError(self.root, f"cannot create the results directory: {exc.strerror}")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.seek(0)
            owner = lock.read().strip() or "another process"
            lock.close()
            raise ScenarioError(
                "--out", f"{self.root} is busy: {owner} is running a study into it; wait for it, "
                "or give another directory"
            ) from None
        lock.seek(0)
        lock.truncate()
        lock.write(f"twin study (pid {os.getpid()})\n")
        lock.flush()
        self._lock = lock

    # --- chunks ------------------------------------------------------------
    def _write_parquet(self, frame: pd.DataFrame, path: Path) -> Path:
        with atomic_output(path) as tmp:
            frame.to_parquet(tmp, index=False)
        return path

    def write_chunk(self, rows: pd.DataFrame) -> Path:
        """Store a finished chunk's rows (atomic)."""
        first = int(rows["case"].iloc[0])
        return self._write_parquet(
            rows, self.chunks / f"part-{first:09d}-{uuid.uuid4().hex[:8]}.parquet"
        )

    def chunk_files(self) -> list[Path]:
        return sorted(self.chunks.glob("part-*.parquet")) if self.chunks.exists() else []

    def _read_chunk(self, path: Path, columns=None) -> pd.DataFrame:
        """A stored chunk; a file that is not one of ours is named, never a traceback."""
        try:
            frame = pd.read_parquet(path, columns=columns)
            if "case" not in frame:
                raise ValueError("no case column")
            return frame
        except (OSError, ValueError, KeyError, TypeError, pa.ArrowException) as exc:
            raise ScenarioError(
                "--out",
                f"the results store {self.root} is damaged: {path} is not a chunk of results "
                f"({str(exc).splitlines()[0][:200] if str(exc) else type(exc).__name__}); "
                "delete that file to compute its cases again, or rerun with --restart",
            ) from None

    def done_cases(self) -> set[int]:
        """Case numbers whose rows are stored (each chunk file read once per store object)."""
        done: set[int] = set()
        for path in self.chunk_files():
            if path not in self._cases:
                cases = self._read_chunk(path, columns=["case"])["case"]
                self._cases[path] = {int(c) for c in cases}
            done |= self._cases[path]
        return done

    def table(self) -> pd.DataFrame:
        """All stored rows, one per case, sorted by case."""
        files = self.chunk_files()
        if not files:
            return pd.DataFrame({"case": pd.Series([], dtype="int64")})
        frames = [self._read_chunk(p) for p in files]
        table = pd.concat(frames, ignore_index=True)
        table = table.drop_duplicates("case").sort_values("case", kind="stable")
        return table.reset_index(drop=True)

    # --- final table --------------------------------------------------------
    def write_results(self, table: pd.DataFrame) -> tuple[Path, Path]:
        """results.parquet and results.csv (atomic; CSV by pyarrow, ~20x faster than pandas)."""
        parquet = self._write_parquet(table, self.root / "results.parquet")
        path = self.root / "results.csv"
        with atomic_output(path) as tmp:
            pa_csv.write_csv(pa.Table.from_pandas(table, preserve_index=False), tmp)
        return parquet, path
