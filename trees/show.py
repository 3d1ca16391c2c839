"""Show a tree without running it: py_trees' unicode rendering, and Graphviz dot."""

from __future__ import annotations

import py_trees

from trees.spec import NodeSpec

_SHAPES = {"sequence": "box", "selector": "octagon", "parallel": "parallelogram"}


def display_tree(spec: NodeSpec) -> py_trees.behaviour.Behaviour:
    """Plain py_trees nodes with the tree's names and structure (skills as leaves)."""
    children = [display_tree(c) for c in spec.children]
    if spec.kind == "sequence":
        return py_trees.composites.Sequence(spec.name, memory=True, children=children)
    if spec.kind == "selector":
        return py_trees.composites.Selector(spec.name, memory=True, children=children)
    if spec.kind == "parallel":
        return py_trees.composites.Parallel(
            spec.name, policy=py_trees.common.ParallelPolicy.SuccessOnAll(), children=children
        )
    if spec.kind == "inverter":
        return py_trees.decorators.Inverter(spec.name, children[0])
    if spec.kind in ("retry", "timeout", "retry_adapt"):
        label = {"retry": "retry", "timeout": "timeout", "retry_adapt": "RetryAdaptPose"}
        return py_trees.decorators.PassThrough(f"{spec.name} <{label[spec.kind]}>", children[0])
    label = spec.name if spec.name.endswith(spec.skill) else f"{spec.name} <{spec.skill}>"
    return py_trees.behaviours.Dummy(label)


def unicode(spec: NodeSpec) -> str:
    return py_trees.display.unicode_tree(display_tree(spec))


def dot(spec: NodeSpec) -> str:
    """Graphviz source: composites as shapes, skills as ellipses with their parameters."""
    lines = [
        "digraph tree {",
        '  graph [rankdir=TB, fontname="Helvetica"];',
        '  node [fontname="Helvetica", fontsize=10];',
    ]
    counter = iter(range(1_000_000))

    def add(node: NodeSpec) -> str:
        ident = f"n{next(counter)}"
        if node.kind == "skill":
            label = f"{node.name}\\n<{node.skill}>"
            shape = "ellipse"
        else:
            label = f"{node.name}\\n[{node.kind}]"
            shape = _SHAPES.get(node.kind, "diamond")
        label = label.replace('"', "'")
        lines.append(f'  {ident} [label="{label}", shape={shape}];')
        for c in node.children:
            lines.append(f"  {ident} -> {add(c)};")
        return ident

    add(spec)
    lines.append("}")
    return "\n".join(lines) + "\n"
