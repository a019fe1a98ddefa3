"""Reading a node graph as the node editor shows it: nodes named as their headers title them,
links that really drive a socket (past muted links and nodes, reroutes, groups), and what drives an
input, for warnings."""
import numpy as np

GREY = (0.8, 0.8, 0.8)            # what an unsupported shader renders as

# Nodes whose output is worked out from their inputs: a warning looks through them for
# the textures (or other nodes) that really drive an input.
_PASS_THROUGH = frozenset({
    "ShaderNodeMix", "ShaderNodeMixRGB", "ShaderNodeMath", "ShaderNodeVectorMath", "ShaderNodeMapRange",
    "ShaderNodeClamp", "ShaderNodeInvert", "ShaderNodeGamma", "ShaderNodeBrightContrast",
    "ShaderNodeHueSaturation", "ShaderNodeRGBCurve", "ShaderNodeVectorCurve", "ShaderNodeFloatCurve",
    "ShaderNodeValToRGB", "ShaderNodeRGBToBW", "ShaderNodeSeparateColor", "ShaderNodeCombineColor",
    "ShaderNodeSeparateRGB", "ShaderNodeCombineRGB", "ShaderNodeSeparateHSV", "ShaderNodeCombineHSV",
    "ShaderNodeSeparateXYZ", "ShaderNodeCombineXYZ", "ShaderNodeMapping", "ShaderNodeVectorRotate",
})


def enum_name(node, prop):
    return node.bl_rna.properties[prop].enum_items[getattr(node, prop)].name


def _header(node):
    """The node's title as the node editor draws it: its label, else its UI name (for math
    and colour-mix nodes the operation, as Blender shows it; images and groups add their name)."""
    if node.label:
        return node.label
    kind = node.bl_idname
    if kind in ("ShaderNodeMath", "ShaderNodeVectorMath"):
        return enum_name(node, "operation")
    if kind == "ShaderNodeMixRGB" or (kind == "ShaderNodeMix" and node.data_type == "RGBA"):
        return enum_name(node, "blend_type")
    image = getattr(node, "image", None) if kind in ("ShaderNodeTexImage", "ShaderNodeTexEnvironment") else None
    if image is not None:
        return f"{node.bl_label} '{image.name}'"
    if kind == "ShaderNodeGroup" and node.node_tree is not None:
        return f"{node.bl_label} '{node.node_tree.name}'"
    return node.bl_label


def node_title(node):
    """``_header``, with the node's (unique) name added where two nodes of its tree share that title."""
    title = _header(node)
    if sum(1 for other in node.id_data.nodes if _header(other) == title) > 1:
        title += f" ({node.name})"
    return title


def _join(names):
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def show(value):
    if np.ndim(value) == 0:
        return f"{float(value):.3g}"
    return "(" + ", ".join(f"{float(v):.3g}" for v in value) + ")"


def link(sock):
    """The link that drives input ``sock``, or None: muted and invalid links drive nothing."""
    if not sock.is_linked:
        return None
    return next((link for link in sock.links if link.is_valid and not link.is_muted), None)


def _by_identifier(sockets, identifier):
    return next((s for s in sockets if s.identifier == identifier), None)


def available(sock):
    """Whether the node editor shows ``sock``. An evaluated tree does not keep that (its Metallic
    BSDF has IOR and Extinction available in F82 mode), so it is read from the original tree."""
    tree = sock.node.id_data
    original = getattr(tree, "original", None)
    if original is not None and original != tree:
        node = original.nodes.get(sock.node.name)
        twin = _by_identifier(node.inputs, sock.identifier) if node is not None else None
        if twin is not None:
            return twin.enabled
    return sock.enabled


def muted_input(node, output):
    """The input a muted node passes to ``output`` (Blender's internal link), or None."""
    return next((link.from_socket for link in node.internal_links if link.to_socket == output), None)


def shader_source(sock):
    """The node driving shader input ``sock``, past reroutes and muted nodes, or None."""
    lk = link(sock)
    while lk is not None:
        node = lk.from_node
        if node.bl_idname == "NodeReroute":
            lk = link(node.inputs[0])
        elif node.mute:
            through = muted_input(node, lk.from_socket)
            lk = link(through) if through is not None else None
        else:
            return node
    return None


def drivers(sock):
    """What drives input ``sock``: (sources, through), lists of node titles.

    Sources are the textures and other nodes that make the value; ``through`` the
    utility nodes between them and ``sock``. Node groups are followed in and out.
    """
    sources, through, seen = [], [], set()

    def title(node, groups):
        return node_title(node) + (f" in {node_title(groups[-1])}" if groups else "")

    def visit(sock, groups):
        lk = link(sock)
        if lk is None:
            return
        node, out = lk.from_node, lk.from_socket
        key = (node.as_pointer(), out.identifier, tuple(g.as_pointer() for g in groups))
        if key in seen:
            return
        seen.add(key)
        kind = node.bl_idname
        if kind == "NodeReroute":
            visit(node.inputs[0], groups)
        elif node.mute:
            inner = muted_input(node, out)
            if inner is not None:
                visit(inner, groups)
        elif kind == "ShaderNodeGroup" and node.node_tree is not None:
            outputs = [n for n in node.node_tree.nodes if n.bl_idname == "NodeGroupOutput"]
            active = [n for n in outputs if n.is_active_output] or outputs
            inner = _by_identifier(active[0].inputs, out.identifier) if active else None
            if inner is not None:
                visit(inner, groups + (node,))
        elif kind == "NodeGroupInput":
            outer = _by_identifier(groups[-1].inputs, out.identifier) if groups else None
            if outer is not None:
                visit(outer, groups[:-1])
        elif kind in _PASS_THROUGH:
            if title(node, groups) not in through:
                through.append(title(node, groups))
            for inp in node.inputs:
                if available(inp):
                    visit(inp, groups)
        elif title(node, groups) not in sources:
            sources.append(title(node, groups))

    visit(sock, ())
    return sources, through


def describe_drivers(sock):
    """ "Image Texture 'wood.png' (through Mix)": what drives ``sock``, and how many sources that names."""
    sources, through = drivers(sock)
    if not sources:                     # utility nodes only, their inputs unlinked (or a muted node)
        sources, through = through[:1] or [node_title(link(sock).from_node)], []
    text = _join(sources)
    return text + (f" (through {_join(through)})" if through else ""), len(sources)


def unsupported_link(sock):
    text, count = describe_drivers(sock)
    return f"{sock.name} is driven by {text}, which {'are' if count > 1 else 'is'} not supported yet"


def active_output(tree, idname):
    """The output node of type ``idname`` that Cycles renders: the active one for All or Cycles,
    else the first; None without one."""
    outputs = [n for n in tree.nodes if n.bl_idname == idname]
    active = [n for n in outputs if n.is_active_output and getattr(n, "target", "ALL") in ("ALL", "CYCLES")]
    active = active or outputs
    return active[0] if active else None
