"""Experiments for moto-brake: offline closed loop, bags, evaluation, plots, the CLI."""
