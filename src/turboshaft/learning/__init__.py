"""The learning core: the paper's sections 3.1-3.3 (Eqs. 1-20), numpy and scipy only.

- :class:`LSSVR` — full multi-input multi-output LSSVR (Eqs. 1-5)
- :func:`select_parameters` — PS: the wrapper criterion of Eq. (10) with backward elimination
- :class:`RRLSSVR` — single-output recursive reduced LSSVR, per output (the baseline)
- :class:`MRRLSSVR` — the paper's multi-output recursive reduced LSSVR (Eqs. 11-20)
- :func:`load_model` — read any of them back from a model file (npz + JSON, no pickle)
"""

from turboshaft.learning.kernels import gaussian_kernel
from turboshaft.learning.lssvr import LSSVR, solve_lssvr_dual
from turboshaft.learning.model_file import FORMAT_VERSION, load_model, save_model
from turboshaft.learning.neural import BPNN
from turboshaft.learning.reduced import MRRLSSVR, RRLSSVR, iter_recursive_reduced
from turboshaft.learning.selection import SelectionResult, select_parameters

__all__ = [
    "LSSVR", "RRLSSVR", "MRRLSSVR", "BPNN", "select_parameters", "SelectionResult", "load_model",
    "save_model", "FORMAT_VERSION", "gaussian_kernel", "solve_lssvr_dual", "iter_recursive_reduced",
]
