"""The project's error types: what the command line and the workflow turn into a message.

Every error a user can cause (a bad scene, option or file) or that a result can legitimately
meet (a criterion that does not apply) is a :class:`MifluidError`; anything else is a bug and
keeps its traceback. Subclasses of ``ValueError`` stay ``ValueError`` for callers that catch it.
"""


class MifluidError(Exception):
    """Base of every error that is the input's fault, not the program's."""


class UsageError(MifluidError, ValueError):
    """A wrong option value or argument (names the option)."""


class InputError(MifluidError, ValueError):
    """An input file (a gesture, a configuration) that cannot be used (names the file)."""


class OutputError(MifluidError, ValueError):
    """An output path that cannot be written or would destroy an input (names the path)."""


class ResultError(MifluidError, ValueError):
    """A file that is not a mifluid result of the kind needed (names the file)."""


class AnalysisError(MifluidError, ValueError):
    """A criterion that cannot judge this result (e.g. no relative flow, unknown group)."""
