"""The bench's one exception type."""


class BenchError(ValueError):
    """A bad spec, a failed render, or a missing compiled module; the message names the spec key or
    the run."""
