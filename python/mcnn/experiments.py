"""Experiments: run_experiment (the runner of `mcnn run`) and a Gymnasium-style Environment."""
from ._mcnn.experiments import Environment, check, resolve, run_experiment

__all__ = ["Environment", "check", "resolve", "run_experiment"]
