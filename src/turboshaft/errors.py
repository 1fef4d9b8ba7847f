"""Typed exceptions of the project.

Each one derives from a built-in exception as well, so that callers that do not know this
project can still catch it (``except ValueError``). A message says what was wrong and what
was expected.
"""


class TurboshaftError(Exception):
    """Base class of every error this project raises on purpose."""


class ConvergenceError(TurboshaftError, RuntimeError):
    """An iterative solve did not converge; the message names the residual and its size."""


class EnvelopeError(TurboshaftError, ValueError):
    """An operating point or input lies outside the range a model or map supports."""


class DimensionError(TurboshaftError, ValueError):
    """An array has the wrong shape or number of columns."""


class ModelFileError(TurboshaftError, ValueError):
    """A model file is damaged, of an unknown version, or does not match what was expected."""


class NotFittedError(TurboshaftError, RuntimeError):
    """An estimator was used before ``fit`` was called."""


class MeasurementError(TurboshaftError, ValueError):
    """A measurement frame that cannot be used (wrong channels, non-finite or impossible values)."""


class EstimatorError(TurboshaftError, ValueError):
    """An estimator that cannot serve: unknown method, wrong inputs or outputs, no model file."""
