"""`rgc skills`: the tree author's reference, read from the code so it cannot drift.

Every node kind of ``trees.kinds`` (composites, decorators), ``subtree``, and every skill of
``skills.registry``: its summary, the first paragraph of its docstring, its parameters (type,
default, range from the ``bounds`` metadata, unit and meaning from ``configs.schema.param``)
or its options (``trees.kinds.Option``), its ports (py_trees ``PortInformation``), and for
parameters that name the user's configs the names valid there (configs/task_poses.yaml,
configs/pcac.yaml).

``rgc skills`` lists the kinds; ``rgc skills NAME`` shows one; ``rgc skills --markdown``
prints the whole reference as Markdown, which README.md carries between the lines
``<!-- skills-reference:start -->`` and ``<!-- skills-reference:end -->``
(``rgc skills --write-readme README.md`` rewrites that block; a test fails when it differs
from ``markdown_reference()``).
"""

from __future__ import annotations

import argparse
import dataclasses
import difflib
import inspect
import json
import textwrap
import types
import typing
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from configs.errors import InputError
from skills.base import SkillParams
from skills.context import SkillConfigs
from skills.registry import skill_names
from trees.kinds import BUILTIN, REQUIRED, NodeKind, find_kind, kind_names

START_MARKER = "<!-- skills-reference:start -->"
END_MARKER = "<!-- skills-reference:end -->"
HEADING = "### Skills and node kinds reference"
SUBTREE = "subtree"
WIDTH = 100  # prose is wrapped here (the README's width); table rows are not

_CATEGORIES = {
    "composite": "composites",
    "decorator": "decorators",
    SUBTREE: "subtree",
    "skill": "skills",
}
_SUBTREE_SUMMARY = "run a named tree of this file or its includes, with parameters"
#: the subtree call's keys (trees.spec reads them): (key, default, meaning)
_SUBTREE_KEYS = (
    ("tree", "required", "the name of a tree of this file or of an included one"),
    (
        "params",
        "{}",
        "values for the parameters the tree declares under its own params (their defaults); "
        'inside the tree, a string "${key}" is replaced by the value',
    ),
    (
        "name",
        "",
        "the call's name (default: the tree's); it prefixes the names of the nodes inside "
        "(name/...), so that each call's nodes are unique",
    ),
)

Names = Callable[[SkillConfigs], list[str]]


def _task_poses(configs: SkillConfigs) -> list[str]:
    return sorted(configs.task_poses.tasks)


def _pcac_tasks(configs: SkillConfigs) -> list[str]:
    return sorted(configs.pcac)


def _config_names(kind: str, param: str) -> tuple[str, Names] | None:
    """The config file whose names a parameter takes, and how to list them; None if none."""
    if param == "pcac":
        return "configs/pcac.yaml", _pcac_tasks
    if (kind, param) in (("MoveToTaskPose", "task"), ("ObserveFeature", "task")):
        return "configs/task_poses.yaml", _task_poses
    if (kind, param) in (("UpdateWorld", "add"), ("UpdateWorld", "remove")):
        return "configs/environment.yaml", _shape_names
    if (kind, param) == ("RefineBoard", "touches"):
        return "configs/touch.yaml", _touch_names
    return None


def _shape_names(configs: SkillConfigs) -> list[str]:
    return list(configs.environment.names)


def _touch_names(configs: SkillConfigs) -> list[str]:
    return list(configs.touch.touches)


@dataclass(frozen=True)
class Table:
    """A titled table of text: its column headers and its rows."""

    title: str
    headers: tuple[str, ...]
    rows: list[tuple[str, ...]]


@dataclass(frozen=True)
class Entry:
    """What the reference says of one kind."""

    name: str
    category: str
    summary: str
    description: str = ""
    tables: list[Table] = field(default_factory=list)
    #: (what, config file, valid names) for parameters that name the user's configs
    names: list[tuple[str, str, list[str]]] = field(default_factory=list)


# -- reading the code ----------------------------------------------------------------------------


def _type_text(tp: Any, required: bool = False) -> str:
    """A parameter's type as a tree author writes it (YAML)."""
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        inner = [a for a in typing.get_args(tp) if a is not type(None)]
        text = " or ".join(_type_text(a) for a in inner)
        return text if required or len(inner) == len(typing.get_args(tp)) else f"{text} or null"
    if origin is Literal:
        choices = [str(c) for c in typing.get_args(tp)]
        return choices[0] if len(choices) == 1 else f"{', '.join(choices[:-1])} or {choices[-1]}"
    if origin is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return f"list of {_type_text(args[0])}"
        return "[" + ", ".join(_type_text(a) for a in args) + "]"
    return getattr(tp, "__name__", str(tp))


def _plain(value: Any) -> Any:
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    return value


def _value_text(value: Any) -> str:
    """A default as YAML writes it (strings bare, tuples as lists, None as null)."""
    if isinstance(value, str):
        return value
    return json.dumps(_plain(value))


def _num(x: float) -> str:
    return f"{x:g}"


def range_text(meta: typing.Mapping[str, Any]) -> str:
    """The bounds of ``configs.schema.bounds`` as an interval: ``(0, 0.5]``, ``>= 0``, ``""``."""
    lo, hi = meta.get("lo"), meta.get("hi")
    left = "(" if meta.get("open_lo") else "["
    if lo is not None and hi is not None:
        return f"{left}{_num(lo)}, {_num(hi)}]"
    if lo is not None:
        return f"{'>' if meta.get('open_lo') else '>='} {_num(lo)}"
    if hi is not None:
        return f"<= {_num(hi)}"
    return ""


def _first_paragraph(obj: Any) -> str:
    doc = inspect.getdoc(obj) if obj is not None else None
    if not doc:
        return ""
    return " ".join(doc.split("\n\n")[0].split()).replace("``", "`")


def parameter_rows(params_cls: type) -> list[tuple[str, ...]]:
    """(name, type, default, range, unit, meaning) for every field of a Params dataclass."""
    hints = typing.get_type_hints(params_cls)
    shared = {f.name for f in dataclasses.fields(SkillParams)}
    # the skill's own parameters first, then those every skill has (timeout_s)
    ordered = sorted(dataclasses.fields(params_cls), key=lambda f: f.name in shared)
    rows = []
    for f in ordered:
        meta = f.metadata
        required = bool(meta.get("required")) or (
            f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        )
        if required:
            default = "required"
        elif f.default_factory is not dataclasses.MISSING:
            default = _value_text(f.default_factory())
        else:
            default = _value_text(f.default)
        rows.append(
            (
                f.name,
                _type_text(hints[f.name], required),
                default,
                range_text(meta),
                str(meta.get("unit", "")),
                str(meta.get("doc", "")),
            )
        )
    return rows


def _port_rows(cls: type) -> list[tuple[str, ...]]:
    rows = []
    for direction, ports in (("input", cls.INPUT_PORTS), ("output", cls.OUTPUT_PORTS)):
        for name, info in ports.items():
            rows.append(
                (
                    name,
                    direction,
                    getattr(info.data_type, "__name__", str(info.data_type)),
                    "yes" if info.required else "no",
                    info.description,
                )
            )
    return rows


def _option_rows(kind: NodeKind) -> list[tuple[str, ...]]:
    return [
        (o.name, "required" if o.default is REQUIRED else _value_text(o.default), o.doc)
        for o in kind.options
    ]


def _entry(kind: NodeKind, configs: SkillConfigs) -> Entry:
    cls = kind.node_class
    tables = []
    if kind.options:
        tables.append(Table("options", ("option", "default", "meaning"), _option_rows(kind)))
    names = []
    if cls is not None:
        tables.append(
            Table(
                "parameters",
                ("parameter", "type", "default", "range", "unit", "meaning"),
                parameter_rows(cls.Params),
            )
        )
        tables.append(
            Table(
                "ports",
                ("port", "direction", "type", "required", "description"),
                _port_rows(cls),
            )
        )
        for f in dataclasses.fields(cls.Params):
            source = _config_names(kind.name, f.name)
            if source is not None:
                names.append((f.name, source[0], source[1](configs)))
    return Entry(
        name=kind.name,
        category=kind.category,
        summary=kind.summary,
        description=_first_paragraph(cls),
        tables=tables,
        names=names,
    )


def _subtree_entry() -> Entry:
    rows = [(k, d, m) for k, d, m in _SUBTREE_KEYS]
    return Entry(
        name=SUBTREE,
        category=SUBTREE,
        summary=_SUBTREE_SUMMARY,
        tables=[Table("keys", ("key", "default", "meaning"), rows)],
    )


def all_names() -> list[str]:
    """Every name ``rgc skills NAME`` knows: the built-in kinds, subtree, then the skills."""
    return [*BUILTIN, SUBTREE, *skill_names()]


def entry(name: str, configs: SkillConfigs | None = None) -> Entry:
    """The reference entry of the kind or skill ``name``.

    Raises:
        InputError: unknown name, with the closest known one.
    """
    if name == SUBTREE:
        return _subtree_entry()
    kind = find_kind(name)
    if kind is None:
        raise InputError(f"unknown skill or node kind '{name}'{_hint(name)}")
    return _entry(kind, configs or SkillConfigs.load())


def _hint(name: str) -> str:
    known = all_names()
    by_lower = {k.lower(): k for k in known}
    near = difflib.get_close_matches(name.lower(), list(by_lower), n=3, cutoff=0.5)
    if near:
        return f"; did you mean {', '.join(by_lower[n] for n in near)}?"
    return f"; known: {', '.join(known)}"


def entries(configs: SkillConfigs | None = None) -> Iterator[Entry]:
    """Every entry, in the order of ``all_names``."""
    configs = configs or SkillConfigs.load()
    for name in all_names():
        yield entry(name, configs)


# -- text ----------------------------------------------------------------------------------------


def _text_table(headers: tuple[str, ...], rows: list[tuple[str, ...]]) -> list[str]:
    widths = [max(len(r[i]) for r in [headers, *rows]) for i in range(len(headers))]
    return [
        "  " + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
        for r in [headers, *rows]
    ]


def text_index() -> str:
    """Every kind and skill with its summary, grouped by category."""
    groups: dict[str, list[tuple[str, str]]] = {c: [] for c in _CATEGORIES}
    for name in kind_names():
        kind = find_kind(name)
        assert kind is not None
        groups[kind.category].append((name, kind.summary))
    groups[SUBTREE].append((SUBTREE, _SUBTREE_SUMMARY))
    width = max(len(n) for g in groups.values() for n, _ in g)
    lines = []
    for category, members in groups.items():
        lines.append(f"{_CATEGORIES[category]}:")
        lines += [f"  {n.ljust(width)}  {s}" for n, s in members]
    lines.append("('rgc skills NAME' shows one with its parameters and ports)")
    return "\n".join(lines)


def text_entry(e: Entry) -> str:
    """One kind's reference as plain text."""
    lines = [f"{e.name} ({e.category}): {e.summary}"]
    if e.description:
        lines += ["", _fill(e.description)]
    for t in e.tables:
        lines.append("")
        if t.rows:
            lines.append(f"{t.title}:")
            lines += _text_table(t.headers, t.rows)
        else:
            lines.append(f"{t.title}: none")
    for param, source, names in e.names:
        lines += ["", _fill(f"valid {param} ({source}): {', '.join(names)}")]
    return "\n".join(lines)


# -- Markdown ------------------------------------------------------------------------------------


def _fill(text: str) -> str:
    """Wrapped at WIDTH, never inside a `code span`."""
    parts = text.split("`")
    kept = "`".join(p.replace(" ", "\0") if i % 2 else p for i, p in enumerate(parts))
    wrapped = textwrap.fill(kept, width=WIDTH, break_long_words=False, break_on_hyphens=False)
    return wrapped.replace("\0", " ")


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def _md_table(t: Table) -> list[str]:
    if not t.rows:
        return [f"No {t.title}."]
    code = {"parameter", "option", "key", "port"}
    lines = ["| " + " | ".join(t.headers) + " |", "|" + "---|" * len(t.headers)]
    for row in t.rows:
        cells = [
            f"`{c}`"
            if t.headers[i] in code or (t.headers[i] == "default" and c not in ("", "required"))
            else _cell(c)
            for i, c in enumerate(row)
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _md_entry(e: Entry) -> list[str]:
    about = f"*{e.category}*: {e.summary}." + (f" {e.description}" if e.description else "")
    lines = [f"#### `{e.name}`", "", _fill(about)]
    for t in e.tables:
        lines += ["", *_md_table(t)]
    for param, source, names in e.names:
        valid = f"Valid `{param}` ({source}): " + ", ".join(f"`{n}`" for n in names) + "."
        lines += ["", _fill(valid)]
    return lines


def markdown_reference(configs: SkillConfigs | None = None) -> str:
    """The whole reference as Markdown (what README.md carries between the markers)."""
    all_entries = list(entries(configs))
    lines = [
        HEADING,
        "",
        _fill(
            "Generated from the code by `rgc skills --markdown`; regenerate this section of "
            "README.md with `rgc skills --write-readme README.md`."
        ),
        "",
        _fill(
            "Every node takes `name` (unique in the tree; default: its kind). A composite takes "
            "`children` (a list of nodes), a decorator one `child`; a skill and `retry_adapt` "
            'take `params` (below) and `ports` (`port: "{key}"`, a blackboard key; a port left '
            "out uses the key of its own name). `rgc skills NAME` shows the same for one kind."
        ),
        "",
        "| kind | category | summary |",
        "|---|---|---|",
        *(f"| `{e.name}` | {e.category} | {_cell(e.summary)} |" for e in all_entries),
    ]
    for e in all_entries:
        lines += ["", *_md_entry(e)]
    return "\n".join(lines) + "\n"


def readme_block(text: str, path: str = "README.md") -> tuple[int, int]:
    """The character span of the text between the reference's markers in ``text``.

    Raises:
        InputError: a marker is missing or they are out of order.
    """
    start, end = text.find(START_MARKER), text.find(END_MARKER)
    if start < 0 or end < start:
        raise InputError(f"{path}: needs the lines {START_MARKER} and {END_MARKER}, in order")
    return start + len(START_MARKER), end


def readme_with_reference(text: str, reference: str, path: str = "README.md") -> str:
    """``text`` with the block between the markers replaced by ``reference``."""
    a, b = readme_block(text, path)
    return text[:a] + "\n\n" + reference + "\n" + text[b:]


def write_readme(path: Path, reference: str) -> bool:
    """Rewrite the reference block of ``path``; True if it changed."""
    try:
        old = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{path}: cannot read: {exc.strerror}") from None
    new = readme_with_reference(old, reference, str(path))
    if new != old:
        path.write_text(new, encoding="utf-8")
    return new != old


def run(args: argparse.Namespace) -> int:
    if args.write_readme:
        path = Path(args.write_readme)
        changed = write_readme(path, markdown_reference())
        print(f"wrote the skills reference into {path}" if changed else f"{path}: up to date")
    elif args.markdown:
        if args.name:
            print("\n".join(_md_entry(entry(args.name))))
        else:
            print(markdown_reference(), end="")
    elif args.name:
        print(text_entry(entry(args.name)))
    else:
        print(text_index())
    return 0
