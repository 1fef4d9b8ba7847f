"""Training states (the engine grid), training sets, hyperparameter search, the shipped model and the baselines."""
