"""Output files that tendrilsim owns: atomic writes, a manifest and a lock per folder.

Every file tendrilsim writes (results, figures, viewers, animations, exports) goes through this
module, so that

* a file appears whole or not at all: it is written into a hidden staging folder next to its
  destination, then moved into place with :func:`os.replace`;
* tendrilsim replaces only what it wrote: each folder it writes into gets a manifest,
  :data:`MANIFEST`, listing its files with their size and modification time; an existing file
  that is not in the manifest (or was changed since) is never overwritten, and nothing is ever
  deleted except tendrilsim's own staging folders;
* writers into one folder are serialised: the folder is locked (``flock`` on the folder itself,
  released by the kernel even when a process is killed); a second writer waits up to
  :data:`LOCK_WAIT` seconds, then gets a clear :class:`~tendrilsim.errors.InputError`;
* a set of files (``result.npz`` and ``summary.json``, the figures of a run) is replaced as a
  whole: once every file is staged, a commit record is written, then the files are moved in. A
  process killed during the moves leaves the record; the next tendrilsim that locks the folder
  finishes the moves (roll forward). A staging folder without a record (killed while writing) is
  removed by the next tendrilsim that locks the folder;
* new folders and files get the usual permissions (``0o777`` / ``0o666`` less the umask).

Staging folders are named ``.tendrilsim-tmp-<pid>-<random>`` so that they are recognisable.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import os
import secrets
import shutil
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from tendrilsim.errors import InputError

__all__ = [
    "LOCK_WAIT",
    "MANIFEST",
    "TMP_PREFIX",
    "Stage",
    "adopt",
    "check_output_file",
    "check_output_folder",
    "locked_folder",
    "staged",
    "write_bytes",
    "write_text",
    "write_with",
]

#: the manifest of the files tendrilsim wrote in a folder
MANIFEST = ".tendrilsim-manifest.json"
#: prefix of staging folders (removed or completed by the next writer)
TMP_PREFIX = ".tendrilsim-tmp-"
#: seconds a writer waits for another writer of the same folder
LOCK_WAIT = 60.0
_COMMIT = "COMMIT.json"
_TEST_HOOK = "TENDRILSIM_TEST_PAUSE"  # "point:seconds", used only by the fault tests


def _pause(point: str, names: Sequence[str] = ()) -> None:
    """Fault-test hook: sleep at ``point`` when ``$TENDRILSIM_TEST_PAUSE`` is ``point:seconds``.

    ``point@name:seconds`` pauses only a staging that writes ``name``.
    """
    spec = os.environ.get(_TEST_HOOK)
    if spec:
        name, _, seconds = spec.rpartition(":")
        if name == point or name in {f"{point}@{n}" for n in names}:
            time.sleep(float(seconds or 0))


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _why(exc: OSError) -> str:
    return exc.strerror or str(exc)


def _mkdirs(folder: Path, flag: str) -> None:
    try:
        folder.mkdir(parents=True, exist_ok=True)  # mode 0o777 less the umask
    except FileExistsError:
        raise InputError(f"{flag}{folder}: exists and is not a folder") from None
    except OSError as exc:
        raise InputError(f"{flag}{folder}: cannot create the folder ({_why(exc)})") from None


# -------------------------------------------------------------------------------------------------
class _Manifest:
    """The manifest of one folder: ``{name: {"size": bytes, "mtime_ns": int}}``."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.files: dict[str, dict[str, int]] = {}
        p = folder / MANIFEST
        try:
            data = json.loads(p.read_text(encoding="utf-8"))
            files = data.get("files", {}) if isinstance(data, dict) else {}
            self.files = {
                str(k): {"size": int(v["size"]), "mtime_ns": int(v["mtime_ns"])}
                for k, v in files.items()
                if isinstance(v, dict)
            }
        except (OSError, ValueError, TypeError, KeyError, AttributeError):
            self.files = {}  # no manifest (or a damaged one): tendrilsim owns nothing here

    def owns(self, name: str) -> bool:
        """Whether ``name`` is tendrilsim's, unchanged since it was written."""
        entry = self.files.get(name)
        if entry is None:
            return False
        try:
            st = (self.folder / name).lstat()
        except OSError:
            return False
        return st.st_size == entry["size"] and st.st_mtime_ns == entry["mtime_ns"]

    def record(self, names: Sequence[str]) -> None:
        for name in names:
            try:
                st = (self.folder / name).lstat()
            except OSError:
                self.files.pop(name, None)
                continue
            self.files[name] = {"size": st.st_size, "mtime_ns": st.st_mtime_ns}

    def save(self) -> None:
        text = json.dumps(
            {
                "written_by": "tendrilsim",
                "about": "files tendrilsim wrote in this folder; it replaces only these",
                "files": dict(sorted(self.files.items())),
            },
            indent=2,
        )
        tmp = self.folder / f"{TMP_PREFIX}{os.getpid()}-{secrets.token_hex(4)}.manifest"
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text + "\n")
            os.replace(tmp, self.folder / MANIFEST)
        finally:
            with contextlib.suppress(OSError):
                tmp.unlink()


def _foreign(folder: Path, name: str, manifest: _Manifest, flag: str) -> str | None:
    """A message if ``folder/name`` exists and is not tendrilsim's to replace, else None."""
    p = folder / name
    if not os.path.lexists(p):
        return None
    if p.is_dir() and not p.is_symlink():
        return f"{flag}{p}: exists and is a folder; not replacing it (choose another name)"
    if manifest.owns(name):
        return None
    why = (
        "was changed since tendrilsim wrote it"
        if name in manifest.files
        else "was not written by tendrilsim"
    )
    return (
        f"{flag}{p}: exists and {why}; not overwriting it (move it away, or choose another output)"
    )


class _Lock:
    """An exclusive ``flock`` on a folder; the kernel releases it if the process dies."""

    def __init__(self, folder: Path, flag: str, wait: float) -> None:
        self.folder = folder
        try:
            self.fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
        except OSError as exc:
            raise InputError(f"{flag}{folder}: cannot open the folder ({_why(exc)})") from None
        deadline = time.monotonic() + wait
        while True:
            try:
                fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                return
            except OSError as exc:
                if exc.errno not in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                    os.close(self.fd)
                    raise InputError(f"{flag}{folder}: cannot lock ({_why(exc)})") from None
            if time.monotonic() >= deadline:
                os.close(self.fd)
                raise InputError(
                    f"{flag}{folder}: another tendrilsim process is writing here (waited "
                    f"{wait:g} s); try again when it has finished"
                )
            time.sleep(0.05)  # short sleeps: Ctrl-C is answered at once

    def release(self) -> None:
        os.close(self.fd)  # closing the descriptor releases the lock


def _recover(folder: Path) -> None:
    """Finish committed stagings, remove abandoned ones (the caller holds the lock)."""
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return
    manifest: _Manifest | None = None
    for entry in entries:
        if not entry.name.startswith(TMP_PREFIX):
            continue
        path = Path(entry.path)
        if entry.is_dir(follow_symlinks=False):
            record = path / _COMMIT
            if record.is_file():
                try:
                    names = [str(n) for n in json.loads(record.read_text(encoding="utf-8"))]
                except (OSError, ValueError, TypeError):
                    names = []
                for name in names:
                    if (path / name).exists():
                        with contextlib.suppress(OSError):
                            os.replace(path / name, folder / name)
                if names:
                    manifest = manifest or _Manifest(folder)
                    manifest.record(names)
            shutil.rmtree(path, ignore_errors=True)
        else:
            with contextlib.suppress(OSError):
                path.unlink()
    if manifest is not None:
        with contextlib.suppress(OSError):
            manifest.save()


@contextlib.contextmanager
def locked_folder(
    folder: str | os.PathLike[str],
    *,
    create: bool = True,
    flag: str = "",
    wait: float | None = None,
) -> Iterator[Path]:
    """Lock ``folder`` (creating it if asked), tidy leftovers of killed runs, yield it.

    Readers use it with ``create=False`` so that they never see a half-replaced set of files.
    """
    d = Path(folder)
    if create:
        _mkdirs(d, flag)
    lock = _Lock(d, flag, LOCK_WAIT if wait is None else wait)
    try:
        with contextlib.suppress(OSError):
            _recover(d)
        yield d
    finally:
        lock.release()


# -------------------------------------------------------------------------------------------------
class Stage:
    """Files being written for one folder: write them under :attr:`path`, by name."""

    def __init__(self, path: Path, names: Sequence[str]) -> None:
        self.path = path
        self.names = list(names)

    def file(self, name: str) -> Path:
        """Where to write ``name`` (it must be one of the names given to :func:`staged`)."""
        if name not in self.names:
            raise ValueError(f"{name!r} was not declared for this staging ({self.names})")
        return self.path / name


def _probe(folder: Path, flag: str) -> None:
    """Check that files can be created in the existing ``folder``."""
    probe = folder / f"{TMP_PREFIX}{os.getpid()}-{secrets.token_hex(4)}.probe"
    try:
        fd = os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except OSError as exc:
        raise InputError(f"{flag}{folder}: cannot write here ({_why(exc)})") from None
    os.close(fd)
    with contextlib.suppress(OSError):
        probe.unlink()


def _nearest_existing(path: Path, flag: str) -> Path:
    p = path.absolute()
    while not p.exists():
        if p.is_symlink():  # a dangling link
            raise InputError(f"{flag}{p}: is a broken symbolic link")
        p = p.parent
    if not p.is_dir():
        raise InputError(f"{flag}{p}: is a file, so {path} cannot be created under it")
    return p


def check_output_folder(
    folder: str | os.PathLike[str],
    names: Sequence[str] = (),
    *,
    flag: str = "",
    adoptable: Callable[[], bool] | None = None,
) -> None:
    """Check, before any work, that ``names`` can be written into ``folder``.

    Nothing is created. Raises :class:`InputError` if the folder cannot be created or written,
    or if one of ``names`` exists there and is not tendrilsim's to replace. ``adoptable``: as
    for :func:`adopt`, files an older tendrilsim wrote (they will be adopted when written).
    """
    d = Path(folder)
    if d.exists() and not d.is_dir():
        raise InputError(f"{flag}{d}: exists and is not a folder; not overwriting it")
    _probe(_nearest_existing(d, flag), flag)
    if d.is_dir():
        manifest = _Manifest(d)
        problems = [m for n in names if (m := _foreign(d, n, manifest, flag))]
        legacy = (
            adoptable is not None
            and not any(n in manifest.files for n in names)
            and all((d / n).is_file() for n in names)
            and adoptable()
        )
        if problems and not legacy:
            raise InputError(problems)


def check_output_file(path: str | os.PathLike[str], *, flag: str = "") -> None:
    """:func:`check_output_folder` for one file."""
    p = Path(path)
    if p.name in ("", ".", ".."):
        raise InputError(f"{flag}{str(path)!r}: expected a file name")
    check_output_folder(p.parent, [p.name], flag=flag)


#: how many :func:`staged` writes are under way in this process (the CLI's Ctrl-C watchdog,
#: ``tendrilsim.cli``, never ends the process while one is)
_WRITING = [0]


def writing() -> bool:
    """Whether a :func:`staged` write is under way in this process."""
    return _WRITING[0] > 0


@contextlib.contextmanager
def staged(
    folder: str | os.PathLike[str], names: Sequence[str], *, flag: str = ""
) -> Iterator[Stage]:
    """Write files ``names`` into ``folder`` all at once, or not at all.

    The body writes each file at ``stage.file(name)``; when it returns, the files replace their
    previous versions together (see the module documentation). On an exception (or Ctrl-C) the
    folder is left as it was. Raises :class:`InputError` if a name exists in ``folder`` and is not
    tendrilsim's (checked before and after writing, under the folder's lock).
    """
    names = [str(n) for n in names]
    for n in names:
        if n in ("", ".", "..", MANIFEST) or "/" in n or n.startswith(TMP_PREFIX):
            raise ValueError(f"not a plain file name: {n!r}")
    d = Path(folder)
    if d.exists() and not d.is_dir():
        raise InputError(f"{flag}{d}: exists and is not a folder; not overwriting it")
    _WRITING[0] += 1
    try:
        with _staged_locked(d, names, flag) as stage:
            yield stage
    finally:
        _WRITING[0] -= 1


@contextlib.contextmanager
def _staged_locked(d: Path, names: list[str], flag: str) -> Iterator[Stage]:
    """:func:`staged`'s work under the folder's lock."""
    with locked_folder(d, flag=flag) as d:
        manifest = _Manifest(d)
        problems = [m for n in names if (m := _foreign(d, n, manifest, flag))]
        if problems:
            raise InputError(problems)
        tmp = d / f"{TMP_PREFIX}{os.getpid()}-{secrets.token_hex(4)}"
        try:
            tmp.mkdir()
        except OSError as exc:
            raise InputError(f"{flag}{d}: cannot write here ({_why(exc)})") from None
        committed = False
        try:
            yield Stage(tmp, names)
            missing = [n for n in names if not (tmp / n).is_file()]
            if missing:
                raise RuntimeError(f"staged files were not written: {missing}")
            mode = 0o666 & ~_umask()
            for n in names:
                os.chmod(tmp / n, mode)
            _pause("staged", names)
            record = tmp / f"{_COMMIT}.part"
            record.write_text(json.dumps(names), encoding="utf-8")
            os.replace(record, tmp / _COMMIT)  # from here on the new set wins
            committed = True
            for i, n in enumerate(names):
                os.replace(tmp / n, d / n)
                if i == 0:
                    _pause("committing", names)
            manifest.record(names)
            manifest.save()
        except OSError as exc:
            if committed:
                raise
            raise InputError(f"{flag}{d}: cannot write ({_why(exc)})") from None
        finally:
            if not committed or not any((tmp / n).exists() for n in names):
                shutil.rmtree(tmp, ignore_errors=True)


def adopt(folder: str | os.PathLike[str], names: Sequence[str], verify: Callable[[], bool]) -> bool:
    """Record ``names`` in ``folder``'s manifest if they exist, are not in it, and ``verify()``.

    For files an older tendrilsim wrote before manifests existed: ``verify`` must check that
    they really are tendrilsim's (e.g. a result folder that loads as one). Returns whether they
    were adopted.
    """
    d = Path(folder)
    if not d.is_dir():
        return False
    with locked_folder(d, create=False) as d:
        manifest = _Manifest(d)
        if any(n in manifest.files for n in names):
            return False
        if not all((d / n).is_file() for n in names) or not verify():
            return False
        manifest.record(list(names))
        manifest.save()
    return True


def write_bytes(path: str | os.PathLike[str], data: bytes, *, flag: str = "") -> Path:
    """Write one file atomically (see :func:`staged`); return its path."""
    p = Path(path)
    with staged(p.parent, [p.name], flag=flag) as st:
        st.file(p.name).write_bytes(data)
    return p


def write_text(path: str | os.PathLike[str], text: str, *, flag: str = "") -> Path:
    """Write one UTF-8 text file atomically (see :func:`staged`); return its path."""
    return write_bytes(path, text.encode("utf-8"), flag=flag)


def write_with(
    path: str | os.PathLike[str], writer: Callable[[Path], Any], *, flag: str = ""
) -> Path:
    """Write one file atomically by calling ``writer(temporary_path)``; return its path."""
    p = Path(path)
    with staged(p.parent, [p.name], flag=flag) as st:
        writer(st.file(p.name))
    return p
