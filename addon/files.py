"""Safe output files: checked before any work starts, written atomically (plain Python, no bpy).

Every file Quaternion Flight writes (.blend, MP4, JSON, CSV, PNG, HTML) goes through
this module:

- :func:`check_output` refuses, with one line naming the option, the path and why,
  an output that cannot be written: a folder where a file is wanted (or a file where a
  folder is wanted), a wrong extension, a parent that is a file, a place that is not
  writable. It runs before any long work, so nothing is rendered or baked in vain.
- Missing folders above an output are created (never refused), but only once the
  checks passed; :class:`Folders` removes again the empty ones it made when the
  command fails, so a failed command leaves the disk as it was.
- :func:`atomic_path` / :func:`atomic_open` write under a temporary name in the same
  folder and ``os.replace`` it onto the target at the end: the target is either the
  old file or the complete new one, never half written, and a failed writer leaves
  the old file untouched. A directory is never replaced.
- Every refusal is one line of at most :data:`LIMIT` characters, long paths cut in the middle.
"""

import contextlib
import os
import shutil
import tempfile

from .names import shorten_path

__all__ = ["LIMIT", "FILE_SUFFIXES", "METRICS_PLOTS", "blend_relative", "check_output", "check_input",
           "missing_folders", "Folders", "atomic_path", "atomic_open", "write_text", "copy_file",
           "metrics_outputs"]

_TMP_MARK = ".qflight-tmp-"
LIMIT = 176          # characters in a refusal: with the CLI's "qflight compare: error: " (24) at most 200
FILE_SUFFIXES = (".json", ".mp4", ".blend", ".yaml", ".csv", ".png", ".html")    # a folder named so: refused


def _fail(option, template, *paths):
    """``ValueError("OPTION " + template.format(*paths))``, the longest path cut first until it fits LIMIT."""
    lead, src = f"{option} " if option else "", [str(p) for p in paths]
    out = list(src)
    while out:
        i = max(range(len(out)), key=lambda k: len(out[k]))
        excess = len(lead + template.format(*out)) - LIMIT
        if excess <= 0 or len(out[i]) <= 24:
            break
        out[i] = shorten_path(src[i], max(24, len(out[i]) - excess))
    return ValueError(lead + template.format(*out))


def _file_like(path):
    """The file extension ``path`` ends with, of :data:`FILE_SUFFIXES` (``""`` for none)."""
    return next((x for x in FILE_SUFFIXES if str(path).lower().endswith(x)), "")


def _nearest_existing(path):
    while not os.path.lexists(path) and os.path.dirname(path) != path:
        path = os.path.dirname(path)
    return path


def missing_folders(path):
    """The folders above ``path`` that do not exist yet, outermost first."""
    out, folder = [], os.path.dirname(os.path.abspath(path))
    while folder and not os.path.lexists(folder) and folder not in out:      # not in: a missing root
        out.append(folder)
        folder = os.path.dirname(folder)
    return out[::-1]


def blend_relative(path, blend_file, option="output"):
    """``path`` with Blender's ``//`` (the .blend's folder) resolved against ``blend_file``.

    An unsaved file has no folder: ``//`` is refused then (Blender would quietly use the
    process's working folder). Other paths are returned as they are.
    """
    path = str(path)
    if not path.startswith("//"):
        return path
    if not blend_file:
        raise _fail(option, "{}: '//' means the .blend file's folder, and this file is not saved yet; "
                    "save it first or give an absolute path", repr(path))
    return os.path.join(os.path.dirname(os.path.abspath(blend_file)), path[2:])


def check_output(path, option="output", suffixes=(), folder=False):
    """Check that ``path`` can be written as the output ``option``; return it absolute.

    ``suffixes``: accepted extensions (lower case, with the dot), empty for any.
    ``folder``: the output is a folder (written into) rather than a file.
    Raises ``ValueError`` with one line naming the option, the path and the reason.
    """
    if not path or not str(path).strip():
        raise ValueError(f"{option}: an empty path is no file name")
    slash = str(path).endswith(("/", os.sep))                 # written as a folder
    path = os.path.abspath(os.path.expanduser(str(path)))
    _check_name(path, option)
    if os.path.islink(path) and not os.path.exists(path):
        raise _fail(option, "{}: is a dangling link (to {}); remove it or give another name", path, os.readlink(path))
    if not folder and os.path.islink(path) and os.path.isfile(path):
        path = os.path.realpath(path)           # written through the link: the link stays, its file is replaced
    if os.path.lexists(path):
        if folder and not os.path.isdir(path):
            raise _fail(option, "{}: is a file, not a folder", path)
        if folder and _file_like(path) and not slash:
            raise _fail(option, f"{{}}: is a folder named like a {_file_like(path)} file; accepted: a folder name "
                        "without a file extension, or this one written with a final /", path)
        if not folder and os.path.isdir(path):
            raise _fail(option, "{}: is a folder; give a file name inside it", path)
        if not folder and not os.path.isfile(path):
            raise _fail(option, "{}: is not a regular file", path)
        if not folder and not os.access(path, os.W_OK):
            raise _fail(option, "{}: the file is read-only", path)
    elif slash and not folder:
        raise _fail(option, "{}: ends in a slash, so it names a folder; give a file name inside it", path + os.sep)
    if suffixes and not folder and not path.lower().endswith(tuple(suffixes)):
        raise _fail(option, f"{{}}: must end in {' or '.join(suffixes)}", path)
    base = path if folder and os.path.isdir(path) else _nearest_existing(os.path.dirname(path))
    if not os.path.isdir(base):
        what = "folder" if folder else "file"
        raise _fail(option, f"{{}}: cannot make the {what}'s folder, {{}} is a file", path, base)
    if not _writable(base):
        raise _fail(option, "{}: the folder {} is not writable", path, base)
    return path


_NAME_MAX, _PATH_MAX = 255, 4095          # bytes, as Linux and macOS file systems allow


def _check_name(path, option):
    """Refuse a path the file system cannot hold (before any work, not at the final rename), or
    one with control characters (a line break in a file name breaks every one-line message)."""
    bad = sorted({c for c in path if ord(c) < 32 or ord(c) == 127})
    if bad:
        raise _fail(option, f"{{}}: contains the control character {bad[0]!r}; accepted: names without control "
                    "characters", repr(path))
    size = len(os.fsencode(path))
    if size > _PATH_MAX:
        raise _fail(option, f"{{}}: the path is {size} bytes long; accepted: at most {_PATH_MAX}", path)
    for name in path.split(os.sep):
        n = len(os.fsencode(name))
        if n > _NAME_MAX:
            raise _fail(option, f"{{}}: the name {{}} is {n} bytes long; accepted: at most {_NAME_MAX}", path, name)


def _writable(folder):
    """Whether a file can be made in ``folder``: tried for real (permissions, read-only disks, root)."""
    if not os.access(folder, os.W_OK | os.X_OK):
        return False
    try:
        fd, probe = tempfile.mkstemp(dir=folder, prefix=_TMP_MARK)
    except OSError:
        return False
    os.close(fd)
    os.remove(probe)
    return True


def check_input(path, option="input", kind="file"):
    """Check that ``path`` is an existing, readable file (``kind='file'``) or folder; return it absolute."""
    if not path or not str(path).strip():
        raise ValueError(f"{option}: an empty path is no {kind} name")
    path = os.path.abspath(os.path.expanduser(str(path)))
    if not os.path.lexists(path):
        raise _fail(option, f"{{}}: no such {kind}", path)
    if os.path.islink(path) and not os.path.exists(path):
        raise _fail(option, "{}: is a dangling link (to {})", path, os.readlink(path))
    if kind == "file" and os.path.isdir(path):
        raise _fail(option, "{}: is a folder, not a file", path)
    if kind == "file" and not os.path.isfile(path):
        raise _fail(option, "{}: is not a regular file", path)
    if not os.access(path, os.R_OK):
        raise _fail(option, "{}: cannot be read (permission denied)", path)
    return path


# The plots a metrics export writes beside the JSON, as <base>_<name>.png, in report order.
METRICS_PLOTS = ("speed", "roll", "trace")


def metrics_outputs(path, option="filepath", plots=True):
    """The files a metrics export writes for ``path``, checked: ``[json, csv(, one png per METRICS_PLOTS)]``.

    ``path`` is ``NAME.json`` (the others go beside it as ``NAME.csv``, ``NAME_speed.png``,
    ``NAME_roll.png``, ``NAME_trace.png``) or a folder (an existing one, or a path ending in a separator):
    then ``metrics.json`` and the others go inside it. An existing folder named like a file
    (``tables.json``, see :data:`FILE_SUFFIXES`) is refused: written ``tables.json/`` it is a folder.
    """
    if not path or not str(path).strip():
        raise ValueError(f"{option}: an empty path is no file name")
    text = os.path.expanduser(str(path))
    slash = text.endswith((os.sep, "/"))
    if os.path.isdir(text) and not slash and _file_like(text):
        raise _fail(option, f"{{}}: is a folder, not a {_file_like(text)} file; accepted: NAME.json, or this "
                    "folder written with a final / (metrics.json goes inside)", os.path.abspath(text))
    if os.path.isdir(text) or slash:
        check_output(text, option, folder=True)
        text = os.path.join(text, "metrics.json")
    base = os.path.splitext(check_output(text, option, (".json",)))[0]
    names = [base + ".json", base + ".csv"] + ([f"{base}_{name}.png" for name in METRICS_PLOTS] if plots else [])
    return [check_output(p, option) for p in names]


class Folders:
    """Creates missing folders for outputs and, on failure, removes those it made that stay empty.

    Use as a context manager around a command: ``with Folders() as f: f.make_parent(p)``.
    On an exception the folders it created are removed deepest first, if empty.
    """

    def __init__(self):
        self.created = []

    def make_parent(self, path):
        return self.make(os.path.dirname(os.path.abspath(path)))

    def make(self, folder):
        for d in missing_folders(os.path.join(os.path.abspath(folder), "x")):
            os.mkdir(d)
            self.created.append(d)
        return folder

    def remove_created(self):
        for d in reversed(self.created):
            with contextlib.suppress(OSError):
                os.rmdir(d)                       # only if empty
        self.created = []

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None:
            self.remove_created()
        return False


@contextlib.contextmanager
def atomic_path(path, allow_empty=False):
    """Yield a temporary path beside ``path``; on success move it onto ``path`` (``os.replace``).

    The temporary name keeps ``path``'s extension (writers that pick the format by it
    still work). If the block raises, or writes nothing (an empty file counts as nothing
    unless ``allow_empty``), the temporary file is removed and ``path`` is left as it was.
    ``path`` must not be a directory; missing folders above it are created.
    """
    path = os.path.abspath(path)
    if os.path.isdir(path):
        raise _fail("", "{} is a folder; not replacing it with a file", path)
    if os.path.islink(path) and os.path.isfile(path):
        path = os.path.realpath(path)           # replace the linked file, keep the link
    folder, name = os.path.split(path)
    os.makedirs(folder, exist_ok=True)
    stem, ext = os.path.splitext(name)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{stem}{_TMP_MARK}", suffix=ext)
    os.close(fd)
    os.remove(tmp)            # keep the unique name only: a writer finding a file there backs it up (.blend1)
    try:
        yield tmp
        if not os.path.isfile(tmp) or (os.path.getsize(tmp) == 0 and not allow_empty):
            raise OSError(f"nothing was written to {shorten_path(path, LIMIT - 23)}")
        if os.path.lexists(path):
            with contextlib.suppress(OSError):
                shutil.copymode(path, tmp)      # keep the replaced file's permissions
        else:
            mask = os.umask(0)
            os.umask(mask)
            os.chmod(tmp, 0o666 & ~mask)        # mkstemp makes 0600; a new file gets the usual mode
        os.replace(tmp, path)
    finally:
        if os.path.lexists(tmp):
            os.remove(tmp)


@contextlib.contextmanager
def atomic_open(path, mode="w", **kwargs):
    """``open`` for writing, atomically: the file appears complete under ``path`` or not at all."""
    if "r" in mode or "a" in mode or "+" in mode:
        raise ValueError(f"atomic_open writes new files only, not mode {mode!r}")
    with atomic_path(path, allow_empty=True) as tmp, open(tmp, mode, **kwargs) as f:
        yield f
        f.flush()
        os.fsync(f.fileno())


def write_text(path, text, encoding="utf-8"):
    """Write ``text`` to ``path`` atomically; return ``path``."""
    with atomic_open(path, "w", encoding=encoding, newline="") as f:
        f.write(text)
    return path


def copy_file(src, dst):
    """Copy ``src`` to ``dst`` atomically (``dst`` is the new file, not a folder); return ``dst``."""
    with atomic_path(dst) as tmp:
        shutil.copyfile(src, tmp)
    return dst
