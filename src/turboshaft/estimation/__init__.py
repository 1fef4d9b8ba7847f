"""Model-based health estimation: the extended Kalman filter baseline."""

from turboshaft.estimation.ekf import ExtendedKalmanFilter

__all__ = ["ExtendedKalmanFilter"]
