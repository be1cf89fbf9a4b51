"""The shim that lets lerobot 0.4.4 import next to the CPU torch build (tests only).

torchvision's compiled ops do not load beside this torch; torchvision imports once the two
op schemas it registers unconditionally exist. HF_HUB_OFFLINE keeps lerobot off the Hub
(on a missing file it would try to download)."""

from __future__ import annotations

import functools
import os
import sys

_libraries: list = []  # op libraries must outlive the call that defines them


@functools.cache
def lerobot_dataset_class():
    os.environ["HF_HUB_OFFLINE"] = "1"
    import torch

    if "torchvision" not in sys.modules:
        lib = torch.library.Library("torchvision", "DEF")
        lib.define("nms(Tensor dets, Tensor scores, float iou_threshold) -> Tensor")
        lib.define("qnms(Tensor dets, Tensor scores, float iou_threshold) -> Tensor")
        _libraries.append(lib)
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    return LeRobotDataset


@functools.cache
def patch_writer_for_numpy2() -> None:
    """lerobot 0.4.4's writer stores a shape-[1] feature by calling float() (or int(), bool())
    on a 1-element array, which numpy 2 refuses. Let ``datasets`` unwrap such arrays first.
    Only lerobot's writer needs it (the benchmark's reference); its reader does not."""
    import numpy as np
    from datasets.features import features as hf

    original = hf.Value.encode_example

    def encode_example(self, value):
        if isinstance(value, np.ndarray) and value.size == 1:
            value = value.reshape(()).item()
        return original(self, value)

    hf.Value.encode_example = encode_example
