"""The tree language's front end: parse and validate a tree file into NodeSpecs, before
anything runs. YAML and BehaviorTree.CPP v4 XML (``trees.xml_source``, read into the same
located document) go through the same validation.

A file holds ``main`` (the tree to run), optional ``include`` (files whose ``trees`` become
available here: paths relative to this file, or ``rgc:NAME`` for the shipped trees) and
``trees`` (named trees, each a ``root`` node and optional ``params`` with defaults). A node is
a mapping with one key, its kind; the kinds, their keys and defaults are the table of
``trees.kinds`` (composites with ``children``, decorators with one ``child``, skills with
``params`` and ``ports``), plus:

- ``subtree``: ``{tree: name, params: {key: value}, ports: {inner: "{outer}"}, autoremap:
  true}``; inside the subtree a string ``"${key}"`` is the parameter, ``ports`` remaps its
  blackboard keys to the caller's, ``autoremap: false`` keeps its other keys its own.

Skill parameters are validated against the skill's declared ones (types, ranges, required)
and its ``check`` against the user's configs (task poses, PCAC tasks); ports wire blackboard
keys (a port left out uses the key of its own name); every required input must be written by
some node. The first problem is reported as ``file:line:column: what was expected``; a bad
subtree argument at the call, with the line inside where it was used.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from configs.errors import ConfigError
from configs.schema import build
from skills.context import SkillConfigs
from skills.registry import skill_names
from trees.kinds import BUILTIN, REQUIRED, NodeKind, closest_kinds, find_kind, node_kind
from trees.paths import SHIPPED_PREFIX, TREES_DIR
from trees.xml_source import load_xml_document
from trees.yaml_source import UNSET, Located, LocatedList, Mark, load_located, read_text

DEFAULT = "\0"  # marks a port left unwired, until check_blackboard resolves it
_PORT = re.compile(r"^\{([A-Za-z_][A-Za-z0-9_/]*)\}$")
_PARAM = re.compile(r"^\$\{([A-Za-z_][A-Za-z0-9_]*)\}$")
_PARAM_ANY = re.compile(r"\$\{([A-Za-z_][A-Za-z0-9_]*)\}")


@dataclass
class NodeSpec:
    """A validated node: what to build, with where it was written.

    Attributes:
        kind: the name of its kind in ``trees.kinds`` (``sequence``, ``retry_adapt``, a skill).
        name: its unique name in the tree (subtree calls prefix it: ``key/insert``).
        mark: where it was written.
        params: the validated ``Params`` of a skill or of ``retry_adapt``, else None.
        ports: port -> blackboard key (without the leading ``/``).
        options: the body's own keys with defaults filled in (``memory``, ``policy``, ...).
        children: the child nodes in order.
    """

    kind: str
    name: str
    mark: Mark
    params: Any = None
    ports: dict[str, str] = field(default_factory=dict)
    options: dict[str, Any] = field(default_factory=dict)
    children: list[NodeSpec] = field(default_factory=list)

    @property
    def node_kind(self) -> NodeKind:
        return node_kind(self.kind)

    @property
    def skill(self) -> str:
        """The skill's name for a skill node, else ``""``."""
        return self.kind if self.node_kind.category == "skill" else ""

    def iterate(self) -> Iterator[NodeSpec]:
        yield self
        for c in self.children:
            yield from c.iterate()


@dataclass
class TreeFile:
    """A parsed tree file with its includes resolved."""

    path: Path
    main: str
    trees: dict[str, Located]
    root: NodeSpec


def _empty(mark: Mark) -> Located:
    out = Located()
    out.mark, out.key_marks, out.keys_at = mark, {}, {}
    return out


def _expect_mapping(value: Any, mark: Mark, what: str) -> Located:
    if not isinstance(value, Located):
        raise mark.error(f"{what} must be a mapping, got {type(value).__name__}")
    return value


def _check_keys(m: Located, allowed: set[str], what: str) -> None:
    for key in m:
        if key not in allowed:
            raise m.keys_at[key].error(
                f"unknown key '{key}' in {what}; expected one of {sorted(allowed)}"
            )


def _substitute(value: Any, params: dict[str, Any], mark: Mark) -> Any:
    """Replace "${name}" strings by subtree parameters, recursively."""
    if isinstance(value, str):
        for name in _PARAM_ANY.findall(value):
            if name not in params or params[name] is UNSET:
                raise mark.error(f"subtree parameter '{name}' is not set; known: {sorted(params)}")
        m = _PARAM.match(value)
        if m:  # the whole string: the parameter's own type
            return params[m.group(1)]
        return _PARAM_ANY.sub(lambda g: str(params[g.group(1)]), value)
    if isinstance(value, Located):
        out = Located({k: _substitute(v, params, value.key_marks[k]) for k, v in value.items()})
        out.mark, out.key_marks, out.keys_at = value.mark, value.key_marks, value.keys_at
        return out
    if isinstance(value, LocatedList):
        out = LocatedList(_substitute(v, params, value.item_marks[i]) for i, v in enumerate(value))
        out.mark, out.item_marks = value.mark, value.item_marks
        return out
    return value


@dataclass
class _Call:
    """A subtree call being expanded: where it was written and how its keys map."""

    tree: str
    given: Located  # the call's parameters, with their marks
    mark: Mark  # the call
    prefix: str  # its nodes' name prefix
    remap: dict[str, str]  # the subtree's blackboard key -> the caller's
    autoremap: bool  # the subtree's other keys are the caller's (else its own)


class _Parser:
    def __init__(self, trees: dict[str, Located], configs: SkillConfigs | None) -> None:
        self.trees = trees
        self.configs = configs
        self.names: dict[str, int] = {}
        self.stack: list[_Call] = []

    def key(self, key: str) -> str:
        """A blackboard key written inside the current subtree calls, in the tree's terms:
        remapped outwards call by call; a call without autoremap keeps its own keys under its
        node prefix (BT.CPP's subtree blackboards)."""
        for call in reversed(self.stack):
            if key in call.remap:
                key = call.remap[key]
            elif not call.autoremap:
                return call.prefix + key
        return key

    def unique(self, base: str) -> str:
        n = self.names.get(base, 0) + 1
        self.names[base] = n
        return base if n == 1 else f"{base} #{n}"

    def node(self, value: Any, mark: Mark, prefix: str, params: dict[str, Any]) -> NodeSpec:
        raw = value
        value = _substitute(value, params, mark)
        m = _expect_mapping(value, mark, "a node")
        if len(m) != 1:
            raise m.mark.error(
                f"a node is a mapping with one key (its kind or skill), got {list(m)}"
            )
        ((name, body),) = m.items()
        bmark = m.key_marks[name]
        if body is None:
            body = _empty(bmark)
        body = _expect_mapping(body, bmark, f"'{name}'")
        if name == "subtree":
            return self.subtree(body, prefix, params)
        kind = find_kind(name)
        if kind is None:
            near = closest_kinds(name)
            hint = f"; did you mean {', '.join(near)}?" if near else ""
            raise m.keys_at[name].error(
                f"unknown node '{name}'{hint} (composites and decorators: "
                f"{[*BUILTIN, 'subtree']}; skills: {skill_names()})"
            )
        _check_keys(body, set(kind.keys), name)
        spec = NodeSpec(
            kind=kind.name,
            name=self.unique(prefix + str(body.get("name", name))),
            mark=bmark,
            options=self.options(kind, body),
        )
        raw_body = raw.get(name) if isinstance(raw, Located) else None
        if kind.node_class is not None:
            spec.params = self.params(kind, body, raw_body)
            spec.ports = self.ports(kind.node_class, body, spec.name)
        if kind.category == "composite":
            children = body.get("children")
            if not isinstance(children, LocatedList) or not children:
                raise body.mark.error(f"'{name}' needs a non-empty list 'children'")
            # each child is substituted as it is parsed, from its source (so that an error
            # can tell a subtree argument from a value written in the subtree)
            source = raw_body.get("children") if isinstance(raw_body, Located) else None
            if not isinstance(source, LocatedList) or len(source) != len(children):
                source = children
            spec.children = [
                self.node(c, children.item_marks[i], prefix, params) for i, c in enumerate(source)
            ]
        elif kind.category == "decorator":
            if "child" not in body:
                raise body.mark.error(f"'{name}' needs a 'child' node")
            child = body["child"]
            if isinstance(raw_body, Located) and "child" in raw_body:
                child = raw_body["child"]
            spec.children = [self.node(child, body.key_marks["child"], prefix, params)]
        return spec

    def options(self, kind: NodeKind, b: Located) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for option in kind.options:
            value = b.get(option.name, option.default)
            problem = option.check(None if value is REQUIRED else value)
            if problem is not None:
                raise b.key_marks.get(option.name, b.mark).error(f"{option.name} {problem}")
            out[option.name] = float(value) if option.name == "duration" else value
        return out

    def subtree(self, b: Located, prefix: str, params: dict) -> NodeSpec:
        _check_keys(b, {"tree", "params", "ports", "autoremap", "name"}, "subtree")
        tree = b.get("tree")
        if not isinstance(tree, str):
            raise b.mark.error("subtree needs 'tree': the name of a tree")
        if tree not in self.trees:
            raise b.key_marks["tree"].error(f"unknown tree '{tree}'; known: {sorted(self.trees)}")
        if any(call.tree == tree for call in self.stack):
            raise b.key_marks["tree"].error(f"subtree '{tree}' includes itself")
        given = b.get("params") or _empty(b.mark)
        _expect_mapping(given, b.key_marks.get("params", b.mark), "subtree params")
        ports = _expect_mapping(
            b.get("ports") or _empty(b.mark), b.key_marks.get("ports", b.mark), "subtree ports"
        )
        remap = {}
        for inner, outer in ports.items():
            m = _PORT.match(outer) if isinstance(outer, str) else None
            if m is None:
                raise ports.key_marks[inner].error(
                    f"subtree port '{inner}' must name a key of the caller as \"{{key}}\", "
                    f"got {outer!r}"
                )
            remap[inner] = m.group(1)
        autoremap = b.get("autoremap", True)
        if not isinstance(autoremap, bool):
            raise b.key_marks["autoremap"].error("autoremap must be true or false")
        call = _Call(tree, given, b.mark, prefix + str(b.get("name", tree)) + "/", remap, autoremap)
        return self.tree(tree, call)

    def tree(self, tree: str, call: _Call | None, prefix: str = "") -> NodeSpec:
        body = self.trees[tree]
        _check_keys(body, {"params", "root"}, f"tree '{tree}'")
        if "root" not in body:
            raise body.mark.error(f"tree '{tree}' needs a 'root' node")
        declared = dict(body.get("params", {}) or {})
        given = call.given if call is not None else {}
        for key in given:
            if key not in declared:
                raise given.keys_at[key].error(
                    f"tree '{tree}' has no parameter '{key}'; it declares {sorted(declared)}"
                )
        declared.update(given)
        if call is None:
            return self.node(body["root"], body.key_marks["root"], prefix, declared)
        self.stack.append(call)
        try:
            return self.node(body["root"], body.key_marks["root"], call.prefix, declared)
        finally:
            self.stack.pop()

    def _call_site(self, raw: Any, key: str) -> tuple[_Call, str] | None:
        """The innermost subtree call whose parameter gave ``key`` its value, if one did."""
        value = raw.get(key) if isinstance(raw, Located) else None
        names = _PARAM_ANY.findall(value) if isinstance(value, str) else []
        if self.stack and names and names[0] in self.stack[-1].given:
            return self.stack[-1], names[0]
        return None

    def params(self, kind: NodeKind, b: Located, raw_body: Any = None) -> Any:
        cls = kind.node_class
        assert cls is not None
        what = kind.name
        mark = b.key_marks.get("params", b.mark)
        raw = b.get("params") or _empty(mark)
        raw = _expect_mapping(raw, mark, f"params of {what}")
        template = raw_body.get("params") if isinstance(raw_body, Located) else None

        def error(key: str, problem: str) -> ConfigError:
            inner = raw.key_marks.get(key, mark) if isinstance(raw, Located) else mark
            site = self._call_site(template, key)
            if site is None:
                return inner.error(problem)
            call, name = site
            # the value came from the call: blame the call site, then say where it was used
            return call.given.key_marks[name].error(
                f"subtree '{call.tree}' parameter '{name}': {problem} "
                f"(used at {inner.file}:{inner.line}:{inner.column})"
            )

        try:
            params = build(cls.Params, dict(raw), "", "")
        except ConfigError as exc:
            key = exc.where.split(".")[0].split("[")[0] if exc.where else ""
            fields = ", ".join(f.name for f in dataclasses.fields(cls.Params))
            raise error(
                key,
                f"{what}: {exc.where}: {exc.problem} (parameters: {fields})"
                if exc.where and exc.where != "(top level)"
                else f"{what}: {exc.problem}",
            ) from None
        check = getattr(cls, "check", None)
        if check is not None and self.configs is not None:
            problem = check(params, self.configs)
            if problem is not None:
                key, text = problem
                raise error(key, f"{what}: {key}: {text}")
        return params

    def ports(self, cls: type, b: Located, node_name: str) -> dict[str, str]:
        mark = b.key_marks.get("ports", b.mark)
        raw = b.get("ports") or _empty(mark)
        raw = _expect_mapping(raw, mark, "ports")
        known = {**cls.INPUT_PORTS, **cls.OUTPUT_PORTS}
        out = {}
        for port, key in raw.items():
            if port not in known:
                raise raw.keys_at[port].error(
                    f"{cls.__name__} has no port '{port}'; its ports: {sorted(known)}"
                )
            m = _PORT.match(key) if isinstance(key, str) else None
            if m is None:
                raise raw.key_marks[port].error(
                    f"port '{port}' must name a blackboard key as \"{{key}}\", got {key!r}"
                )
            out[port] = self.key(m.group(1))
        keys = getattr(cls, "PORT_KEYS", {})
        for port in known:
            # unwired: the key of the port's own name, or the one the class names for it (a
            # node that reads and updates a key has an input and an output port on that key);
            # check_blackboard then keeps an optional input private unless some node of the
            # tree writes that key
            out.setdefault(port, DEFAULT + self.key(keys.get(port, port)))
        return out


def load_document(path: Path) -> Located:
    """A tree file as a located document: YAML, or BehaviorTree.CPP XML (``.xml``)."""
    if path.suffix.lower() == ".xml":
        return load_xml_document(path, read_text(path))
    return _expect_mapping(load_located(path), Mark(str(path), 1, 1), "a tree file")


def resolve_include(name: str, including: Path, mark: Mark) -> Path:
    """The file an ``include`` entry names: ``rgc:NAME`` a shipped tree (``trees/NAME`` of
    the installed package), anything else a path relative to the including file."""
    if name.startswith(SHIPPED_PREFIX):
        target = TREES_DIR / name.removeprefix(SHIPPED_PREFIX)
        if not target.is_file():
            shipped = sorted(
                SHIPPED_PREFIX + str(p.relative_to(TREES_DIR))
                for p in [*TREES_DIR.glob("*.yaml"), *TREES_DIR.glob("*/*.yaml")]
            )
            raise mark.error(
                f"included file '{name}' is not a shipped tree (looked for {target}); "
                f"shipped: {shipped}"
            )
        return target.resolve()
    target = (including.parent / name).resolve()
    if not target.is_file():
        hint = ""
        if (TREES_DIR / name).is_file() or (TREES_DIR / Path(name).name).is_file():
            hint = (
                f"; the shipped trees are named rgc:..., e.g. '{SHIPPED_PREFIX}tasks/buttons.yaml'"
            )
        raise mark.error(
            f"included file '{name}' does not exist (looked for {target}, relative to "
            f"{including.name}){hint}"
        )
    return target


def _load_with_includes(path: Path, seen: set[Path]) -> tuple[Located, dict[str, Located]]:
    doc = load_document(path)
    _check_keys(doc, {"main", "include", "trees"}, "a tree file")
    trees: dict[str, Located] = {}
    includes = doc.get("include") or LocatedList()
    if not isinstance(includes, LocatedList):
        raise doc.key_marks["include"].error("include must be a list of file paths")
    for i, inc in enumerate(includes):
        target = resolve_include(str(inc), path, includes.item_marks[i])
        if target in seen:
            continue
        seen.add(target)
        _, inc_trees = _load_with_includes(target, seen)
        trees.update(inc_trees)
    own = doc.get("trees")
    if own is None:
        own = _empty(doc.mark)
    own = _expect_mapping(own, doc.key_marks.get("trees", doc.mark), "trees")
    for name, body in own.items():
        trees[name] = _expect_mapping(body, own.key_marks[name], f"tree '{name}'")
    return doc, trees


def parse_tree_file(path: str | Path, configs: SkillConfigs | None = None) -> TreeFile:
    """Parse and validate ``path`` and its includes into a NodeSpec tree.

    Skill parameters that name the user's configs (task poses, PCAC tasks and the forces
    they control) are checked against ``configs`` (default: the shipped configs/).

    Raises:
        ConfigError: ``file:line:column: problem`` for the first problem found.
    """
    path = Path(path).resolve()
    doc, trees = _load_with_includes(path, {path})
    main = doc.get("main")
    if not isinstance(main, str):
        raise Mark(str(path), 1, 1).error("the file needs 'main': the name of the tree to run")
    if main not in trees:
        raise doc.key_marks["main"].error(f"main tree '{main}' not found; trees: {sorted(trees)}")
    parser = _Parser(trees, configs or SkillConfigs.load())
    root = parser.tree(main, None)
    check_blackboard(root)
    return TreeFile(path=path, main=main, trees=trees, root=root)


def check_blackboard(root: NodeSpec) -> None:
    """Resolve unwired ports, then check every required input key is written by some node.

    An unwired port uses the key of its own name, except an optional input whose key no node
    writes: that one stays private to its node (an adapted offset must not leak into another
    task's motion through a shared default key).
    """
    written: set[str] = set()
    for spec in root.iterate():
        cls = _node_class(spec)
        if cls is not None:
            for p in cls.OUTPUT_PORTS:
                spec.ports[p] = spec.ports[p].removeprefix(DEFAULT)
                written.add(spec.ports[p])
    for spec in root.iterate():
        cls = _node_class(spec)
        if cls is None:
            continue
        for port, info in cls.INPUT_PORTS.items():
            key = spec.ports[port]
            if key.startswith(DEFAULT):
                key = key.removeprefix(DEFAULT)
                if not info.required and key not in written:
                    key = f"_private/{spec.name}/{port}"
                spec.ports[port] = key
            if info.required and not info.has_default and key not in written:
                raise spec.mark.error(
                    f"{spec.skill or spec.kind} reads blackboard key '{key}' (port '{port}') "
                    "that no node of the tree writes"
                )


def _node_class(spec: NodeSpec) -> type | None:
    return spec.node_kind.node_class
