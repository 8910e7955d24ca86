"""Reading input files and writing outputs safely, for the thin I/O layers.

Inputs (:func:`read_input_text`, :func:`read_toml`): only regular files are read (a FIFO
would hang, a directory is no file), at most :data:`MAX_INPUT_BYTES`, as UTF-8 (a leading
byte-order mark dropped); TOML is guarded before it is parsed (:func:`check_toml_text`:
nesting, dotted-key depth, number length), so the parser never goes quadratic. Every
failure is a :class:`~twin.errors.ScenarioError` naming the file (and the line).

Outputs (:func:`atomic_output`, :func:`atomic_write_text`, :func:`write_json`,
:func:`save_figure`): a regular file (or a new one) is replaced only by a complete one: the
content goes to a temporary file beside it, which then takes its place (``os.replace``); a
symlink is followed and its target replaced the same way; a device or a FIFO is written to
directly (it cannot be replaced). A failure leaves what was there before and raises
:class:`~twin.errors.OutputError` naming the output and the reason. Temporary files are
named ``.<name>.<pid>.<random>.tmp`` (``<name>`` shortened with a hash when the whole would
pass the file system's name limit); those left by a killed process are removed on the next
write into the same folder. An existing file keeps its permissions; a new one gets the usual
ones (0666 less the umask), like any file the user's shell would create. JSON is standard
JSON: a number that is not finite is written as ``null`` (:func:`json_safe`).

The output plan (:class:`OutputPlan`, :func:`plan_outputs`): the command line validates every
output a command names (``--json``, ``--rrd``, ``--csv``, ``--figure``, ``--out``, ``-o``)
before the command runs (:func:`check_plan`): a bad one, the scenario itself, or two outputs
on one path are refused with the option named, and nothing is written.
"""

from __future__ import annotations

import errno
import glob
import hashlib
import json
import math
import operator
import os
import re
import shutil
import stat
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from itertools import accumulate, count
from pathlib import Path

from .errors import OutputError, ScenarioError

_TMP_SUFFIX = ".tmp"


MAX_INPUT_BYTES = 64 * 2**20
"""Largest input file read (64 MiB): a scenario of 10,000 clamps is about 1 MB."""

MAX_NESTING = 16
"""Deepest nesting of tables, arrays and dotted keys in an input file (the schemas need 4)."""

MAX_NUMBER_DIGITS = 4300
"""Longest number literal read (Python's own limit for decimal integers, a guard against
quadratic conversion); no physical value needs more than 17 digits."""


def read_input_text(path: str | Path, what: str = "scenario file") -> str:
    """The text of an input file (UTF-8; a leading byte-order mark is dropped).

    Raises:
        ScenarioError: naming the file: missing, not a regular file, larger than
            :data:`MAX_INPUT_BYTES`, unreadable, not UTF-8.
    """
    path = Path(path)
    try:
        info = path.stat()
    except FileNotFoundError:
        raise ScenarioError(str(path), f"no such {what}") from None
    except OSError as exc:
        raise ScenarioError(str(path), f"cannot be read: {exc.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        kind = "a directory" if stat.S_ISDIR(info.st_mode) else "not a regular file"
        raise ScenarioError(str(path), f"is {kind}; a {what} must be a regular file")
    if info.st_size > MAX_INPUT_BYTES:
        raise ScenarioError(str(path), f"is {info.st_size / 2**20:.0f} MiB; a {what} is at most "
                                       f"{MAX_INPUT_BYTES // 2**20} MiB")
    try:
        with path.open("rb") as handle:
            data = handle.read(MAX_INPUT_BYTES + 1)
    except OSError as exc:
        raise ScenarioError(str(path), f"cannot be read: {exc.strerror}") from None
    if len(data) > MAX_INPUT_BYTES:  # it grew while we looked
        raise ScenarioError(str(path), f"is larger than {MAX_INPUT_BYTES // 2**20} MiB")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(
            str(path),
            f"is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start}); "
            f"save the {what} as UTF-8",
        ) from None
    return text.removeprefix("\ufeff")  # a BOM some editors write: not part of the TOML


# Tokens of a TOML text that the guard looks at; strings and comments are matched whole so
# that nothing inside them counts.
_TOKEN_PATTERNS = (
    r'"""(?:[^"\\]|\\.|"(?!""))*"""',  # multi-line basic string
    r"'''(?:[^']|'(?!''))*'''",  # multi-line literal string
    r'"(?:[^"\\\n]|\\.)*"',  # basic string
    r"'[^'\n]*'",  # literal string
    r"#[^\n]*",  # comment
    r"[0-9][0-9_]*",  # the digits of a number
    r"[\[\]{}=,.\n]",  # structure
)
_TOML_TOKENS = re.compile("|".join(_TOKEN_PATTERNS), re.DOTALL)


def _line(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


_STRINGS_AND_COMMENTS = re.compile("|".join(_TOKEN_PATTERNS[:5]), re.DOTALL)
_DOTTED = re.compile(f"\\.(?:[^.=,\\n\\[\\]{{}}]*+\\.){{{MAX_NESTING - 1}}}")
_NOT_BRACKETS = bytes(set(range(256)) - set(b"[]{}"))
_BRACKET_WEIGHT = bytes.maketrans(b"[{]}", b"\x02\x02\x00\x00")  # a step of weight - 1
_DIGITS_AS_ZERO = str.maketrans("0123456789_", "0" * 11)


def check_toml_text(text: str, source: str) -> None:
    """Refuse, before parsing, TOML that would cost the parser more than linear time.

    Three guards, each of which only refuses what validation would refuse after parsing:
    brackets (arrays, inline tables) nested more than :data:`MAX_NESTING` deep, a dotted key
    or table header of more than :data:`MAX_NESTING` parts (the parser is quadratic in it),
    and a number literal of more than :data:`MAX_NUMBER_DIGITS` digits. Strings and comments
    do not count. Linear in the text, in C throughout: about a tenth of the parser's own time
    (4 to 15 % in ``benchmarks/toml_guard.py``). Only a text that may fail is scanned token by token
    (:func:`_locate`), to name the line.

    Raises:
        ScenarioError: naming ``source`` and the line.
    """
    code = _STRINGS_AND_COMMENTS.sub(" ", text)
    weights = code.encode("utf-8", "replace").translate(_BRACKET_WEIGHT, _NOT_BRACKETS)
    depths = list(map(operator.sub, accumulate(weights), count(1)))  # depth after each bracket
    suspect = bool(depths) and (max(depths) > MAX_NESTING or min(depths) < 0)
    if (suspect or _DOTTED.search(code)
            or "0" * (MAX_NUMBER_DIGITS + 1) in code.translate(_DIGITS_AS_ZERO)):
        _locate(text, source)  # the exact scan, only for a text that may fail


def _locate(text: str, source: str) -> None:
    """The guards of :func:`check_toml_text` token by token, raising with the line."""
    depth = dots = 0
    for match in _TOML_TOKENS.finditer(text):
        token = match.group()
        first = token[0]
        if first in "\"'#":
            continue
        if first == ".":
            dots += 1
            if dots >= MAX_NESTING:
                raise ScenarioError(source, f"line {_line(text, match.start())}: a dotted key "
                                            f"of more than {MAX_NESTING} parts nests tables "
                                            f"more than {MAX_NESTING} deep")
            continue
        if first.isdigit():
            if len(token) > MAX_NUMBER_DIGITS and len(token.replace("_", "")) > MAX_NUMBER_DIGITS:
                raise ScenarioError(source, f"line {_line(text, match.start())}: a number of "
                                            f"{len(token.replace('_', ''))} digits (at most "
                                            f"{MAX_NUMBER_DIGITS}); no physical value has as many")
            continue
        dots = 0
        if first in "[{":
            depth += 1
            if depth > MAX_NESTING:
                raise ScenarioError(source, f"line {_line(text, match.start())}: nests arrays "
                                            f"or tables more than {MAX_NESTING} deep")
        elif first in "]}":
            depth = max(depth - 1, 0)


def parse_toml(text: str, source: str) -> dict:
    """Parse TOML text (:func:`check_toml_text` first); malformed or absurdly nested input is
    a ScenarioError naming ``source``."""
    import tomllib

    check_toml_text(text, source)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(source, f"is not valid TOML: {exc}") from None
    except RecursionError:
        raise ScenarioError(source, "nests arrays or tables too deeply to be a twin file") from None
    except ValueError as exc:  # e.g. Python's limit on the digits of an integer
        raise ScenarioError(source, f"holds a value that cannot be read: {exc}") from None


def read_toml(path: str | Path, what: str = "scenario file") -> dict:
    """Read and parse a TOML input file (:func:`read_input_text`, :func:`parse_toml`)."""
    return parse_toml(read_input_text(path, what), str(path))


def _file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


_MODE = _file_mode()


def _reason(exc: OSError) -> str:
    if exc.errno == errno.ENOSPC:
        return "no space left on the device"
    if exc.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
        return "permission denied" if exc.errno != errno.EROFS else "read-only file system"
    if exc.errno == errno.ENAMETOOLONG:
        return "file name too long"
    return exc.strerror or str(exc)


def _name_max(folder: Path) -> int:
    """Longest file name the file system of ``folder`` (or of its nearest existing
    ancestor) takes [characters; bytes, strictly]."""
    for candidate in (folder, *folder.parents):
        try:
            return int(os.pathconf(candidate, "PC_NAME_MAX"))
        except (OSError, ValueError):
            continue
    return 255


_TMP_RANDOM = 8  # characters tempfile.mkstemp adds


def _tmp_stem(name: str, folder: Path) -> str:
    """The part of a temporary's name taken from the target's: the name itself, or, when
    ``.<name>.<pid>.<random>.tmp`` would be longer than the file system allows, its start
    and a hash of the whole (still unique per target)."""
    room = _name_max(folder) - (len(f"..{os.getpid()}.") + _TMP_RANDOM + len(_TMP_SUFFIX))
    if len(name.encode()) <= room:
        return name
    digest = hashlib.sha256(name.encode()).hexdigest()[:12]
    head = name.encode()[: max(room - 13, 1)].decode("utf-8", "ignore")
    return f"{head}~{digest}"


def _remove_stale_temporaries(folder: Path, stem: str) -> None:
    """Delete ``.<stem>.<pid>.*.tmp`` in ``folder`` whose writing process is gone."""
    for tmp in folder.glob(f".{glob.escape(stem)}.*{_TMP_SUFFIX}"):
        parts = tmp.name[len(stem) + 2:].split(".")
        if not parts[0].isdigit() or _alive(int(parts[0])):
            continue
        try:
            tmp.unlink()
        except OSError:
            pass  # another writer's cleanup got there first, or no permission: harmless


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _writable(mode: int, path: Path) -> bool:
    # no write bit at all: read-only on purpose, even for a user (root) who could override it
    return bool(mode & 0o222) and os.access(path, os.W_OK)


def _existing_ancestor(path: Path) -> tuple[Path, os.stat_result]:
    """The nearest ancestor of ``path`` that exists, and its stat (folders are created
    from there down)."""
    for folder in path.parents:
        try:
            return folder, folder.stat()
        except (FileNotFoundError, NotADirectoryError):
            continue
    return Path("/"), Path("/").stat()


def _check_new_in(path: Path, option: str | None) -> None:
    """A file or folder ``path`` that does not exist yet can be created: its nearest existing
    ancestor is a writable folder, and every name on the way fits the file system."""
    folder, info = _existing_ancestor(path)
    if not stat.S_ISDIR(info.st_mode):
        raise OutputError(path, f"a folder on its path ({folder}) is a regular file", option)
    if not _writable(info.st_mode, folder) or not os.access(folder, os.X_OK):
        raise OutputError(path, f"its folder {folder} is read-only", option)
    limit = _name_max(folder)
    for part in path.relative_to(folder).parts:
        if len(part.encode()) > limit:
            raise OutputError(path, f"the name {part[:40]!r}... is {len(part.encode())} bytes; "
                                    f"this file system takes at most {limit}", option)


def _target(path: Path, option: str | None = None) -> tuple[Path, bool, int]:
    """(the file to write, whether it can be replaced, the mode it gets); raises OutputError if
    it cannot be written. An existing file keeps its mode; a new one gets 0666 less the umask."""
    target = path
    try:
        target = path.resolve() if path.is_symlink() else path
        info = target.stat()
    except FileNotFoundError:
        _check_new_in(target, option)
        return target, True, _MODE
    except NotADirectoryError:
        raise OutputError(path, "a folder on its path is a regular file", option) from None
    except OSError as exc:
        if exc.errno == errno.ENAMETOOLONG:
            _check_new_in(target, option)  # names the part that is too long
        raise OutputError(path, _reason(exc), option) from None
    if stat.S_ISDIR(info.st_mode):
        raise OutputError(path, "is a directory; give a file name", option)
    if not stat.S_ISREG(info.st_mode):
        return target, False, 0  # a device or a FIFO: written to, never replaced
    if not _writable(info.st_mode, target):
        raise OutputError(path, "is read-only; it was left as it is", option)
    return target, True, stat.S_IMODE(info.st_mode)


@contextmanager
def atomic_output(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path to write ``path``'s new content to; it takes ``path``'s place
    only when the block ends without an exception (see the module doc).

    Raises:
        OutputError: the output cannot be written (what was there is kept).
    """
    path = Path(path)
    option = _PLANNED.get(os.path.abspath(path))
    target, replaceable, mode = _target(path, option)
    folder = target.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        raise OutputError(path, f"its folder {folder} is not a directory", option) from None
    except OSError as exc:
        raise OutputError(path, f"cannot create its folder {folder}: {_reason(exc)}",
                          option) from None
    stem = _tmp_stem(target.name, folder)
    _remove_stale_temporaries(folder, stem)
    try:
        fd, name = tempfile.mkstemp(prefix=f".{stem}.{os.getpid()}.", suffix=_TMP_SUFFIX,
                                    dir=folder)
    except OSError as exc:
        raise OutputError(path, f"cannot write in {folder}: {_reason(exc)}", option) from None
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        if replaceable:
            os.chmod(tmp, mode)
            os.replace(tmp, target)
        else:
            with open(tmp, "rb") as source, open(target, "wb") as sink:
                shutil.copyfileobj(source, sink)
    except OSError as exc:
        raise OutputError(path, _reason(exc), option) from exc
    finally:
        tmp.unlink(missing_ok=True)


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write text (UTF-8) to ``path`` safely (:func:`atomic_output`); returns the path."""
    with atomic_output(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


# --- JSON -------------------------------------------------------------------------------

def json_safe(value):
    """``value`` with every non-finite float (inf, -inf, NaN) replaced by None, recursively
    through dicts, lists and tuples (numpy scalars and arrays become Python numbers and lists).

    The rule of every JSON twin writes: JSON has no infinite or NaN numbers (Python's
    ``Infinity`` and ``NaN`` are not JSON), so a value that is not a finite number is
    ``null``, which each field's documentation reads as "no finite value" (an unbounded
    safety factor, a least mu that does not exist).
    """
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if type(value).__module__ == "numpy":
        return json_safe(value.tolist())
    return value


def _dump(value, **options) -> str:
    try:
        return json.dumps(value, allow_nan=False, **options)
    except ValueError:  # a non-finite number: the slow path, only then
        return json.dumps(json_safe(value), allow_nan=False, **options)


def dumps_json(data: dict) -> str:
    """JSON with one top-level field per line and one line per entry of a list of records.

    Readable (a clamp per line) and linear in size: each line goes through json's C
    encoder, which the ``indent`` option would switch off. Standard JSON only: a number that
    is not finite is written as ``null`` (:func:`json_safe`).
    """
    lines = []
    for key, value in data.items():
        name = json.dumps(str(key))
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            rows = ",\n    ".join(_dump(v) for v in value)
            lines.append(f"  {name}: [\n    {rows}\n  ]")
        else:
            lines.append(f"  {name}: {_dump(value)}")
    return "{\n" + ",\n".join(lines) + "\n}\n"


def dumps_json_indented(data, default=None) -> str:
    """``json.dumps(data, indent=2)`` for small documents (summaries, manifests), standard
    JSON only (:func:`json_safe`)."""
    return _dump(data, indent=2, default=default) + "\n"


def write_json(path: str | Path, data: dict) -> Path:
    """Write ``data`` as JSON (:func:`dumps_json`) to ``path`` safely."""
    return atomic_write_text(path, dumps_json(data))


# --- figures ----------------------------------------------------------------------------

FIGURE_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff",
                  "webp", "pgf", "raw", "rgba")
"""File types a figure can be written as (matplotlib's Agg canvas), by suffix."""


def figure_format(path: str | Path, option: str = "--figure") -> str:
    """The figure type named by ``path``'s suffix (``"png"``); refuses a path without one.

    Raises:
        ScenarioError: naming ``option``: no suffix, or one matplotlib cannot write.
    """
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in FIGURE_FORMATS:
        given = f"ends in .{suffix}" if suffix else "has no file type suffix"
        raise ScenarioError(option, f"{str(path)!r} {given}; a figure is written as "
                                    f"{', '.join('.' + f for f in FIGURE_FORMATS[:5])} ...")
    return suffix


def save_figure(fig, path: str | Path, **options) -> Path:
    """Write a matplotlib figure to exactly ``path`` (its type from the suffix, nothing
    appended), atomically (:func:`atomic_output`); ``options`` go to ``fig.savefig``."""
    fmt = figure_format(path)
    with atomic_output(path) as tmp, open(tmp, "wb") as handle:
        fig.savefig(handle, format=fmt, **options)
    return Path(path)


# --- the output plan of a command -------------------------------------------------------

@dataclass(frozen=True)
class Output:
    """One output a command will write.

    Attributes:
        option: The command-line option that names it (``--json``), for messages.
        path: The path as given.
        kind: ``"file"``, ``"figure"`` (a file whose suffix names a :data:`FIGURE_FORMATS`
            type) or ``"folder"`` (a folder the command fills, ``study --out``).
        suffixes: Suffixes a file must end in (``(".rrd",)``); empty for any.
    """

    option: str
    path: str
    kind: str = "file"
    suffixes: tuple[str, ...] = ()


@dataclass(frozen=True)
class OutputPlan:
    """Every output of a command and the inputs no output may overwrite, validated."""

    outputs: tuple[Output, ...]
    inputs: tuple[str, ...] = ()


def _same(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.abspath(os.path.realpath(a)) == os.path.abspath(os.path.realpath(b))


def _is_device(path: Path) -> bool:
    try:
        return not stat.S_ISREG(path.stat().st_mode) and not stat.S_ISDIR(path.stat().st_mode)
    except OSError:
        return False


def check_output(output: Output) -> None:
    """Refuse an output that cannot be written, before anything is (see :func:`check_plan`)."""
    path = Path(output.path)
    if not output.path:
        raise ScenarioError(output.option, "is an empty path")
    if output.kind != "folder":
        _target(path, output.option)  # a folder, read-only, not creatable: named first
        if output.kind == "figure":
            figure_format(path, output.option)
        if output.suffixes and not str(path).endswith(output.suffixes):
            raise ScenarioError(output.option, f"{output.path!r} must end in "
                                               f"{' or '.join(output.suffixes)}")
        return
    try:
        info = path.stat()
    except FileNotFoundError:
        _check_new_in(path, output.option)
        return
    except NotADirectoryError:
        raise OutputError(path, "a folder on its path is a regular file", output.option) from None
    except OSError as exc:
        raise OutputError(path, _reason(exc), output.option) from None
    if not stat.S_ISDIR(info.st_mode):
        raise ScenarioError(output.option, f"{path} is a file; give a folder for the outputs")
    if not _writable(info.st_mode, path):
        raise OutputError(path, "is a read-only folder", output.option)


def check_plan(plan: OutputPlan) -> OutputPlan:
    """Validate every output of a command before it runs, so that a bad one writes nothing.

    Each output: its suffix (``--rrd`` a ``.rrd``, ``--figure`` a figure type), a file that
    is not a folder, not read-only, in a folder that is or can be made (nearest existing
    ancestor a writable folder), names within the file system's limit; a folder that is not
    a file. Together: no output is one of the inputs (the scenario), and no two outputs are
    one file (devices such as /dev/null excepted).

    Raises:
        ScenarioError: naming the option (a suffix, an input, two outputs on one path).
        OutputError: naming the path and the option (what the file system refuses).
    """
    outputs = [o for o in plan.outputs if o.path is not None]
    _PLANNED.clear()
    for output in outputs:
        check_output(output)
    for output in outputs:
        for given in plan.inputs:
            if given and _same(Path(output.path), Path(given)) and not _is_device(Path(given)):
                raise ScenarioError(output.option, f"{output.path} is the input file {given}; "
                                                   "give another path for the output")
    files = [o for o in outputs if not _is_device(Path(o.path))]
    for i, first in enumerate(files):
        for second in files[i + 1:]:
            if _same(Path(first.path), Path(second.path)):
                raise ScenarioError(second.option, f"{second.path} is also the path of "
                                                   f"{first.option}; give each output its own")
    _PLANNED.update({os.path.abspath(o.path): o.option for o in outputs if o.kind != "folder"})
    return plan


_PLANNED: dict[str, str] = {}
"""Output path -> the option that named it, from the last plan checked: a failure while
writing (a full disk) names the option too."""


# Options of the command line that name outputs: dest -> (option, kind, suffixes); per verb
# where it differs (``VERB`` or ``VERB SUBVERB``).
_OUTPUT_OPTIONS = {
    "json": ("--json", "file", ()),
    "rrd": ("--rrd", "file", (".rrd",)),
    "csv": ("--csv", "file", ()),
    "figure": ("--figure", "figure", ()),
    "out": ("--out", "folder", ()),
    "output": ("-o", "file", ()),
}
_PER_VERB = {
    "reproduce": {"figures_dir": ("--figures-dir", "folder", ())},
    "record": {"screenshots": ("--screenshots", "folder", ())},
    "fmu cross-check": {"output": ("-o", "folder", ())},
    "hold": {"table": ("--table", "file", (".parquet",))},  # twin.setpoints' Monte Carlo
}
_INPUTS = ("scenario", "study", "experiment", "optimizer", "plant", "fmu", "fmus")


def command_plan(args) -> OutputPlan:
    """The output plan of a parsed command line (an ``argparse.Namespace`` of ``twin``)."""
    verb = " ".join(str(v) for v in (getattr(args, "command", None),
                                     getattr(args, "fmu_command", None)) if v)
    options = {**_OUTPUT_OPTIONS, **_PER_VERB.get(verb, {})}
    if verb == "record" and getattr(args, "screenshots", None):
        options.pop("out")  # the recordings to render: an input then
    outputs = []
    for dest, (option, kind, suffixes) in options.items():
        value = getattr(args, dest, None)
        if isinstance(value, (str, os.PathLike)):
            outputs.append(Output(option, os.fspath(value), kind, suffixes))
    inputs = []
    for dest in _INPUTS:
        value = getattr(args, dest, None)
        values = value if isinstance(value, list) else [value]
        inputs += [os.fspath(v) for v in values if isinstance(v, (str, os.PathLike))]
    return OutputPlan(tuple(outputs), tuple(inputs))


def plan_outputs(args) -> OutputPlan:
    """:func:`command_plan` of ``args``, validated (:func:`check_plan`); the command line
    calls it before any command runs."""
    return check_plan(command_plan(args))
