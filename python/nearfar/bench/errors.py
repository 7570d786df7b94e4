"""The bench's exception types."""


class BenchError(ValueError):
    """A bad spec, a failed render, or a missing compiled module; the message names the spec key or
    the run."""


class MissingDependency(BenchError):
    """An optional package a spec needs is not installed (e.g. pyoidn for a denoised method); the
    message is one line naming the ``pip install`` that fixes it. The command lines exit with 2."""
