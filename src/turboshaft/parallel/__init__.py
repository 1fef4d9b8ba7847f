"""Running many independent jobs: serially, on a local Dask cluster or an existing scheduler, with progress lines."""
