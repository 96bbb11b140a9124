"""Experiments: run_experiment (the runner of `mcnn run`) and a Gymnasium-style Environment."""
from ._mcnn.experiments import Environment, run_experiment

__all__ = ["Environment", "run_experiment"]
