"""The package's exceptions."""

from typing import Optional

__all__ = ["EpicyclicError", "ModelError", "SolveError"]


class EpicyclicError(Exception):
    """Base class of every error raised by epicyclic."""


class ModelError(EpicyclicError, ValueError):
    """Bad input: an invalid model, an unknown key, a bad ``set`` path or value, a bad argument.

    The message is the CLI's (the field, the value with its unit, what was expected);
    ``field`` is the dotted path of the offending field (``"stage1.drive_pressure_angle_deg"``)
    when the error names one, else ``None``.
    """

    def __init__(self, message: str, field: Optional[str] = None) -> None:
        super().__init__(message)
        self.field = field

    def __reduce__(self):  # pickles with its field (Dask sends exceptions between processes)
        return (type(self), (str(self), self.field))


class SolveError(EpicyclicError, RuntimeError):
    """A valid model whose solve failed: singular system, diverged Newton iterations, an unstable
    integration, undefined load sharing."""
