"""Health estimation: one interface for every method, the registry of methods, and the
model-based baseline (the extended Kalman filter)."""

from turboshaft.errors import EstimatorError
from turboshaft.estimation.ekf import ExtendedKalmanFilter
from turboshaft.estimation.filters import LowPassFilter
from turboshaft.estimation.interface import ESTIMATED, HealthEstimator, LearnedEstimator
from turboshaft.estimation.registry import METHODS, create, method, shipped_model_path

__all__ = ["ExtendedKalmanFilter", "ESTIMATED", "EstimatorError", "HealthEstimator", "LearnedEstimator",
           "LowPassFilter", "METHODS", "create", "method", "shipped_model_path"]
