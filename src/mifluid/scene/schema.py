"""A small declarative schema for scene files, with errors that name their place.

Each node validates a raw YAML value and returns it normalised (quantities in
SI, defaults filled in). Problems are collected as ``(path, message)`` pairs so
that a user sees every mistake of a file at once. The same nodes render the
reference page ``docs/scenes.md`` (:func:`reference_markdown`).
"""

from .units import SI_UNIT, UnitError, parse_quantity

REQUIRED = object()


class Context:
    """What validation needs besides the value: the problems so far and D."""

    def __init__(self):
        self.problems = []
        self.dimension = 2

    def problem(self, path, message):
        self.problems.append((path, message))


class Node:
    def __init__(self, doc="", default=REQUIRED):
        self.doc = doc
        self.default = default

    def type_text(self):
        raise NotImplementedError


# The magnitudes a quantity of a scene may have (SI): products such as k T² / m or a step count
# stay far from the float range (1e±308) for any value between them.
LEAST_MAGNITUDE, LARGEST_MAGNITUDE = 1e-30, 1e30


class Quantity(Node):
    """A number with a physical dimension; ``minimum``/``exclusive`` bound it."""

    def __init__(self, dimension, doc="", default=REQUIRED, minimum=None, exclusive=False):
        super().__init__(doc, default)
        self.dimension, self.minimum, self.exclusive = dimension, minimum, exclusive

    def validate(self, value, path, ctx):
        try:
            number = parse_quantity(value, self.dimension)
        except UnitError as error:
            ctx.problem(path, str(error))
            return None
        if number != number or abs(number) == float("inf"):
            ctx.problem(path, f"must be finite, got {value!r}")
            return None
        if not LEAST_MAGNITUDE <= abs(number) <= LARGEST_MAGNITUDE and number != 0:
            ctx.problem(path, f"{value!r} is beyond any physical value ({LEAST_MAGNITUDE:g} to "
                        f"{LARGEST_MAGNITUDE:g} {SI_UNIT[self.dimension]}): check the units")
            return None
        if self.minimum is not None:
            if self.exclusive and number <= self.minimum:
                ctx.problem(path, f"must be > {self.minimum:g} {SI_UNIT[self.dimension]}, got {value!r}")
            elif not self.exclusive and number < self.minimum:
                ctx.problem(path, f"must be >= {self.minimum:g} {SI_UNIT[self.dimension]}, got {value!r}")
        return number

    def type_text(self):
        bound = ""
        if self.minimum is not None:
            bound = f", {'>' if self.exclusive else '>='} {self.minimum:g}"
        return f"{self.dimension} [{SI_UNIT[self.dimension]}]{bound}"


class Vector(Node):
    """D quantities of one dimension (D is the scene's ``dimension``)."""

    def __init__(self, dimension, doc="", default=REQUIRED):
        super().__init__(doc, default)
        self.item = Quantity(dimension)

    def validate(self, value, path, ctx):
        if not isinstance(value, list) or len(value) != ctx.dimension:
            ctx.problem(path, f"must be a list of {ctx.dimension} values (one per axis), got {value!r}")
            return None
        return [self.item.validate(v, f"{path}[{i}]", ctx) for i, v in enumerate(value)]

    def type_text(self):
        return f"list of D {self.item.type_text()}"


class Flags(Node):
    """D booleans, one per axis."""

    def validate(self, value, path, ctx):
        if not isinstance(value, list) or len(value) != ctx.dimension or not all(
                isinstance(v, bool) for v in value):
            ctx.problem(path, f"must be a list of {ctx.dimension} booleans (one per axis), got {value!r}")
            return None
        return list(value)

    def type_text(self):
        return "list of D booleans"


class Scalar(Node):
    """A plain value of a Python type, optionally restricted to ``choices``."""

    def __init__(self, kind, doc="", default=REQUIRED, choices=None, minimum=None):
        super().__init__(doc, default)
        self.kind, self.choices, self.minimum = kind, choices, minimum

    def validate(self, value, path, ctx):
        if not isinstance(value, self.kind) or (self.kind is int and isinstance(value, bool)):
            ctx.problem(path, f"must be {self.type_text()}, got {value!r}")
            return None
        if self.choices is not None and value not in self.choices:
            ctx.problem(path, f"must be one of {', '.join(map(str, self.choices))}; got {value!r}")
            return None
        if self.minimum is not None and value < self.minimum:
            ctx.problem(path, f"must be >= {self.minimum}, got {value!r}")
            return None
        return value

    def type_text(self):
        if self.choices is not None:
            return " | ".join(map(str, self.choices))
        text = {int: "integer", str: "string", bool: "boolean", list: "list"}[self.kind]
        return text if self.minimum is None else f"{text} >= {self.minimum}"


class Either(Node):
    """The first of several nodes whose validation succeeds (e.g. ``auto`` or a length)."""

    def __init__(self, options, doc="", default=REQUIRED):
        super().__init__(doc, default)
        self.options = options

    def validate(self, value, path, ctx):
        messages = []
        for option in self.options:
            trial = Context()
            trial.dimension = ctx.dimension
            result = option.validate(value, path, trial)
            if not trial.problems:
                return result
            messages.append(trial.problems[0][1])
        ctx.problem(path, " or ".join(messages))
        return None

    def type_text(self):
        return " or ".join(option.type_text() for option in self.options)


class Record(Node):
    """A mapping with fixed keys; unknown keys are errors."""

    def __init__(self, fields, doc="", default=REQUIRED):
        super().__init__(doc, default)
        self.fields = fields

    def validate(self, value, path, ctx):
        if not isinstance(value, dict):
            ctx.problem(path or "scene", f"must be a mapping, got {value!r}")
            return None
        result = {}
        for key in value:
            if key not in self.fields:
                ctx.problem(_join(path, key), f"unknown key {key!r}; expected one of {', '.join(self.fields)}")
        for key, node in self.fields.items():
            here = _join(path, key)
            if key in value and value[key] is None and node.default is None:
                result[key] = None          # an optional value left empty
            elif key in value:
                result[key] = node.validate(value[key], here, ctx)
            elif node.default is REQUIRED:
                ctx.problem(here, f"missing (required: {node.type_text()})")
                result[key] = None
            else:
                result[key] = node.default
        return result

    def type_text(self):
        return "mapping"


class Tagged(Node):
    """A mapping whose ``type`` key selects one of several records."""

    def __init__(self, variants, doc="", default=REQUIRED):
        super().__init__(doc, default)
        self.variants = variants

    def validate(self, value, path, ctx):
        if not isinstance(value, dict):
            ctx.problem(path, f"must be a mapping with a 'type', got {value!r}")
            return None
        kind = value.get("type")
        if kind not in self.variants:
            ctx.problem(_join(path, "type"), f"must be one of {', '.join(self.variants)}; got {kind!r}")
            return None
        body = {k: v for k, v in value.items() if k != "type"}
        result = self.variants[kind].validate(body, path, ctx)
        if result is not None:
            result["type"] = kind
        return result

    def type_text(self):
        return "mapping with type: " + " | ".join(self.variants)


class Named(Node):
    """A mapping from user-chosen names to values of one node."""

    def __init__(self, item, doc="", default=REQUIRED, min_items=0):
        super().__init__(doc, default)
        self.item, self.min_items = item, min_items

    def validate(self, value, path, ctx):
        if not isinstance(value, dict) or len(value) < self.min_items:
            ctx.problem(path, f"must be a mapping of at least {self.min_items} named entries, got {value!r}")
            return None
        return {str(name): self.item.validate(item, _join(path, name), ctx) for name, item in value.items()}

    def type_text(self):
        return "mapping of name → entry"


class Sequence(Node):
    """A list of values of one node."""

    def __init__(self, item, doc="", default=REQUIRED, min_items=0):
        super().__init__(doc, default)
        self.item, self.min_items = item, min_items

    def validate(self, value, path, ctx):
        if not isinstance(value, list) or len(value) < self.min_items:
            ctx.problem(path, f"must be a list of at least {self.min_items} items, got {value!r}")
            return None
        return [self.item.validate(v, f"{path}[{i}]", ctx) for i, v in enumerate(value)]

    def type_text(self):
        return f"list of {self.item.type_text()}"


def _join(path, key):
    return f"{path}.{key}" if path else str(key)


def reference_markdown(node, title, intro):
    """Render a schema as a Markdown reference page (one table per mapping)."""
    lines = [f"# {title}", "", intro, ""]

    def table(record, path):
        lines.extend([f"## `{path or 'top level'}`", "", "| key | type | default | meaning |",
                      "|---|---|---|---|"])
        nested = []
        for key, child in record.fields.items():
            default = "required" if child.default is REQUIRED else f"`{child.default!r}`"
            cells = (f"`{key}`", child.type_text(), default, child.doc)
            lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |")
            nested.append((key, child))
        lines.append("")
        for key, child in nested:
            walk(child, _join(path, key))

    def walk(child, path):
        if isinstance(child, Record):
            table(child, path)
        elif isinstance(child, Tagged):
            for kind, record in child.variants.items():
                table(record, f"{path} (type: {kind})")
        elif isinstance(child, (Named, Sequence)):
            walk(child.item, f"{path}.<name>" if isinstance(child, Named) else f"{path}[]")
        elif isinstance(child, Either):
            for option in child.options:
                walk(option, path)

    walk(node, "")
    return "\n".join(lines) + "\n"
