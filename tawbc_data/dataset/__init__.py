"""Collected rollouts as LeRobot v3.0 datasets: feature names, writer, reader (and MCAP logs)."""

from tawbc_data.dataset.meta import DatasetError
from tawbc_data.dataset.reader import Dataset, Frames, find_datasets, load
from tawbc_data.dataset.writer import DatasetWriter

__all__ = ["Dataset", "DatasetError", "DatasetWriter", "Frames", "find_datasets", "load"]
