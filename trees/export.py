"""BehaviorTree.CPP v4 XML: export a validated tree (for Groot) and load such XML back with
py_trees' own parser.

Skills become leaf tags named after the skill, their parameters attributes (vectors written
BT.CPP's way, ``a;b;c``) and their ports ``{key}`` remappings. Composites use BT.CPP's tags
(Sequence, Fallback, Parallel); decorators the tags of py_trees' decorators, which its parser
knows (Retry, Timeout, Inverter) and RetryAdaptPose. Subtrees are exported expanded, as one
BehaviorTree.
"""

from __future__ import annotations

import dataclasses
import functools
import xml.etree.ElementTree as ET
from pathlib import Path

import py_trees
import yaml
from py_trees.parsers.behaviour_tree_xml import XMLParserError, parse_behaviour_tree_xml

from configs.errors import InputError
from skills.context import SkillContext
from skills.registry import get_skill, skill_names
from skills.retry_adapt import RetryAdaptPose
from trees.spec import NodeSpec

_COMPOSITES = {"sequence": "Sequence", "selector": "Fallback", "parallel": "Parallel"}


def _text(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, tuple | list):
        if any(isinstance(v, tuple | list) for v in value):  # nested: a YAML flow list
            return yaml.safe_dump([list(v) for v in value], default_flow_style=True).strip()
        return ";".join(_text(v) for v in value)
    return str(value)


def _params(elem: ET.Element, params) -> None:
    if params is None:
        return
    for f in dataclasses.fields(params):
        elem.set(f.name, _text(getattr(params, f.name)))


def _ports(elem: ET.Element, ports: dict[str, str]) -> None:
    for port, key in ports.items():
        if not key.startswith("_private/"):
            elem.set(port, "{" + key + "}")


def _element(spec: NodeSpec) -> ET.Element:
    if spec.kind in _COMPOSITES:
        elem = ET.Element(_COMPOSITES[spec.kind], name=spec.name)
        if spec.kind == "parallel":
            elem.set("success_count", "-1" if spec.options["policy"] == "all" else "1")
    elif spec.kind == "retry":
        elem = ET.Element("Retry", name=spec.name, num_failures=str(spec.options["num_failures"]))
    elif spec.kind == "timeout":
        elem = ET.Element("Timeout", name=spec.name, duration=str(spec.options["duration"]))
    elif spec.kind == "inverter":
        elem = ET.Element("Inverter", name=spec.name)
    elif spec.kind == "retry_adapt":
        elem = ET.Element("RetryAdaptPose", name=spec.name)
        _params(elem, spec.params)
        _ports(elem, spec.ports)
    else:
        elem = ET.Element(spec.skill, name=spec.name)
        _params(elem, spec.params)
        _ports(elem, spec.ports)
    for child in spec.children:
        elem.append(_element(child))
    return elem


def to_xml(root: NodeSpec, tree_id: str) -> str:
    """The tree as BehaviorTree.CPP v4 XML, with a TreeNodesModel for Groot."""
    doc = ET.Element("root", BTCPP_format="4", main_tree_to_execute=tree_id)
    bt = ET.SubElement(doc, "BehaviorTree", ID=tree_id)
    bt.append(_element(root))
    model = ET.SubElement(doc, "TreeNodesModel")
    for name in skill_names():
        cls = get_skill(name)
        node = ET.SubElement(model, "Action", ID=name)
        for port in cls.INPUT_PORTS:
            ET.SubElement(node, "input_port", name=port)
        for port in cls.OUTPUT_PORTS:
            ET.SubElement(node, "output_port", name=port)
    deco = ET.SubElement(model, "Decorator", ID="RetryAdaptPose")
    ET.SubElement(deco, "output_port", name="offset")
    ET.indent(doc)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(doc, encoding="unicode") + "\n"


def load_xml(path: str | Path, ctx: SkillContext) -> py_trees.behaviour.Behaviour:
    """Build a runnable tree from BT.CPP XML with py_trees' parser and rgc's skills."""
    registry = {name: functools.partial(get_skill(name), ctx=ctx) for name in skill_names()}
    registry["RetryAdaptPose"] = functools.partial(RetryAdaptPose, ctx=ctx)
    try:
        return parse_behaviour_tree_xml(str(path), node_registry=registry)
    except (ValueError, TypeError, ET.ParseError, XMLParserError) as exc:
        raise InputError(f"{path}: {exc}") from None
