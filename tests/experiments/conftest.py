import pytest


@pytest.fixture(scope="session")
def grid(tmp_path_factory):
    """The 121 x 64 grid, generated once per test session into a private cache folder."""
    import os

    from turboshaft.experiments.training_data import grid_data

    os.environ["TURBOSHAFT_CACHE"] = str(tmp_path_factory.mktemp("cache"))
    return grid_data(workers=2)
