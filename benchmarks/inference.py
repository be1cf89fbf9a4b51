"""Student inference at deployment: one control step at batch 1 on one core, ONNX vs eager PyTorch.

The default student (hierarchical ring encoder, ROA adaptation encoder, 512-256-128 actor)
exported by tawbc-distill's ``export_onnx`` and run by onnxruntime with one intra-op
thread, against the same module in eager PyTorch with one thread, on the same inputs.
Medians over repeats of --steps calls, then:

    onnx ms per step: <value>            (target <= 0.5 ms: 2.5 % of the 20 ms step at 50 Hz)
    ratio eager/onnx: <value>

Usage: python benchmarks/inference.py [--steps 2000] [--repeats 5]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from distill.cli import export_onnx
from distill.networks import Student, StudentConfig


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    import onnxruntime as ort

    torch.set_num_threads(1)
    student = Student(StudentConfig()).eval()
    rng = np.random.default_rng(0)
    inputs = {
        "proprio": rng.normal(size=(1, 70)).astype(np.float32),
        "extero": rng.normal(size=(1, 200)).astype(np.float32),
        "history": rng.normal(size=(1, student.cfg.history, 70)).astype(np.float32),
    }
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "student.onnx"
        export_onnx(student, path)
        opts = ort.SessionOptions()
        opts.intra_op_num_threads, opts.inter_op_num_threads = 1, 1
        sess = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
    tensors = {k: torch.from_numpy(v) for k, v in inputs.items()}
    mean_onnx = sess.run(["mean"], inputs)[0]
    with torch.inference_mode():
        mean_torch = student(tensors["proprio"], tensors["extero"], tensors["history"])[0].numpy()
    np.testing.assert_allclose(mean_onnx, mean_torch, atol=1e-5)

    def time_onnx():
        start = time.perf_counter()
        for _ in range(args.steps):
            sess.run(["mean", "std"], inputs)
        return (time.perf_counter() - start) / args.steps

    def time_eager():
        start = time.perf_counter()
        with torch.inference_mode():
            for _ in range(args.steps):
                student(tensors["proprio"], tensors["extero"], tensors["history"])
        return (time.perf_counter() - start) / args.steps

    time_onnx(), time_eager()  # warm-up
    onnx, eager = [], []
    for _ in range(args.repeats):
        onnx.append(time_onnx())
        eager.append(time_eager())
    m_onnx, m_eager = statistics.median(onnx), statistics.median(eager)
    print(f"batch 1, one thread, {args.steps} steps x {args.repeats} repeats (medians)")
    print(f"{'':8s} {'ms/step':>9s}")
    print(f"{'onnx':8s} {m_onnx * 1e3:9.4f}")
    print(f"{'eager':8s} {m_eager * 1e3:9.4f}")
    print(f"onnx ms per step: {m_onnx * 1e3:.4f}")
    print(f"ratio eager/onnx: {m_eager / m_onnx:.2f}")


if __name__ == "__main__":
    main()
