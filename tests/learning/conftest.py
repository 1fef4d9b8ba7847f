import pytest

from turboshaft.learning.synthetic import smooth_problem


@pytest.fixture
def problem():
    return smooth_problem()
