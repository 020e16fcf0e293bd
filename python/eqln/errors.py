"""The exceptions eqln raises.

Every one is a subclass of :class:`eqln.Error` and of the built-in exception Python code
expects for its kind, so ``except ValueError`` catches bad data as it would for numpy or
scikit-learn. The message names the place: the column and row of a table, the file, line
and column of a CSV or model file, or the argument.
"""

from __future__ import annotations


class Error(Exception):
    """Base class of every error eqln raises."""


class DataError(Error, ValueError):
    """The demonstrations cannot be used: a missing column, a non-finite value, a shape
    mismatch, time that does not increase, or a box that does not fit."""


class ConfigError(Error, ValueError):
    """An argument or configuration value is out of range or unknown."""


class ModelFileError(Error, ValueError):
    """A model file (or its text) is not a valid eqln model."""


class FileError(Error, OSError):
    """A file could not be read or written."""


class TrainingError(Error, RuntimeError):
    """Training failed: every start diverged."""


class ExportError(Error, ValueError):
    """Code could not be generated for the model (or written where asked)."""


__all__ = [
    "Error",
    "DataError",
    "ConfigError",
    "ModelFileError",
    "FileError",
    "TrainingError",
    "ExportError",
]
