# Copyright 2026 lfd_ambiguity contributors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
Where a journal lives: identify the path before touching it, create a journal whole, privately.

Absent paths get a journal built in a temporary file (O_EXCL, 0600) and linked into place,
folders 0700; regular files of the user running the node are opened; anything else is refused
untouched, with the reason and the way out.
"""

import errno
import os
from pathlib import Path
import pwd
import sqlite3
import stat
import tempfile
from typing import Callable, Optional

from ..errors import JournalError


def refuse(path: Path, text: str, reason: str) -> JournalError:
    """Return the refusal of the journal at ``path``: ``journal <path> <text>``."""
    return JournalError(f'journal {path}{"" if text.startswith(":") else " "}{text}', reason)


def _owner(uid: int) -> str:
    try:
        return pwd.getpwuid(uid).pw_name
    except KeyError:
        return f'uid {uid}'


def identify(path: Path, what: str = '') -> Optional[os.stat_result]:
    """
    Return the lstat of ``path`` if it is a regular file of ours, None if it is absent.

    Anything else (a symlink, a directory, a device, a FIFO, another user's file) is refused
    untouched, with the reason.
    """
    try:
        status = os.lstat(path)
    except FileNotFoundError:
        return None
    except NotADirectoryError:
        raise refuse(path, f': cannot create it: a part of {path.parent} is a file, not a '
                     'folder; set journal_path to a path in a folder',
                     'journal_unavailable') from None
    except OSError as error:
        raise refuse(path, f'{what}cannot be examined ({error.strerror})',
                     'journal_unavailable') from None
    kind = ('a symbolic link' if stat.S_ISLNK(status.st_mode) else
            'a directory' if stat.S_ISDIR(status.st_mode) else
            None if stat.S_ISREG(status.st_mode) else
            'a device, FIFO or socket')
    if kind is not None:
        raise refuse(path, f'{what}is {kind}, not a regular file: it was left untouched; set '
                     'journal_path to a regular file (or a path that does not exist yet)',
                     'journal_not_regular')
    if status.st_uid != os.geteuid():
        raise refuse(path, f'{what}belongs to {_owner(status.st_uid)}, not to the user '
                     f'running the node ({_owner(os.geteuid())}): it was left untouched; run '
                     'the node as its owner or set journal_path to a file of your own',
                     'journal_not_regular')
    return status


def private(descriptor: int, status: os.stat_result) -> None:
    """Tighten an open file to 0600 if its mode lets anyone else in."""
    if stat.S_IMODE(status.st_mode) & 0o077:
        os.fchmod(descriptor, 0o600)


def _make_folders(folder: Path) -> None:
    """Create ``folder`` and every missing parent, each mode 0700."""
    missing = []
    while not folder.exists():
        missing.append(folder)
        if folder.parent == folder:
            break
        folder = folder.parent
    for created in reversed(missing):
        try:
            os.mkdir(created, 0o700)
        except FileExistsError:
            continue
        os.chmod(created, 0o700)   # the umask may have narrowed it; never widened


def _fsync_folder(folder: Path) -> None:
    descriptor = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(descriptor)   # a new directory entry survives a power cut too
    finally:
        os.close(descriptor)


def writable_folder(path: Path) -> None:
    """Refuse a folder SQLite cannot create the -wal and -shm in, naming it and the fix."""
    folder = path.parent
    if folder.is_dir() and not os.access(folder, os.W_OK | os.X_OK):
        raise refuse(path, f'cannot be written: its folder {folder} is read-only (SQLite '
                     f'creates {path.name}-wal and -shm beside it); make the folder writable '
                     f'(chmod u+w {folder}) or set journal_path to a writable folder',
                     'journal_readonly')


def creation_error(path: Path, error: OSError) -> JournalError:
    """Name a read-only folder as such, with the fix; any other failure as it is."""
    if error.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
        folder = Path(error.filename) if error.filename else path.parent
        return refuse(path, f'cannot be created: {folder} is read-only ({error.strerror}); '
                      f'make it writable (chmod u+w {folder}) or set journal_path to a '
                      'writable folder', 'journal_readonly')
    return refuse(path, f'cannot be created: {error}', 'journal_unavailable')


def install(path: Path, fill: Callable[[sqlite3.Connection], None],
            replace: bool = False) -> None:
    """
    Create a complete journal at the absent ``path``, never a half-made one.

    It is filled in a private temporary file (O_EXCL, 0600), fsynced, then linked into place,
    which fails if anything appeared there meanwhile (``replace``: renamed over the journal
    the caller holds, which the copy supersedes).
    """
    _make_folders(path.parent)
    writable_folder(path)
    descriptor, temporary = tempfile.mkstemp(prefix=f'.{path.name}.', suffix='.new',
                                             dir=path.parent)
    try:
        os.fchmod(descriptor, 0o600)
        db = sqlite3.connect(temporary, isolation_level=None)
        try:
            db.execute('PRAGMA journal_mode=MEMORY')   # a half-made file is never linked
            fill(db)
        finally:
            db.close()
        os.fsync(descriptor)
        if replace:
            os.replace(temporary, path)
        else:
            os.link(temporary, path)
    finally:
        os.close(descriptor)
        if os.path.lexists(temporary):
            os.unlink(temporary)
    _fsync_folder(path.parent)
