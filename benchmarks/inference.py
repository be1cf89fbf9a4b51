"""Student inference at deployment: one control step at batch 1 on one core, ONNX vs eager PyTorch.

The default student (hierarchical ring encoder, ROA adaptation encoder, 512-256-128 actor)
exported by tawbc-distill's ``export_onnx`` and run by onnxruntime with one intra-op
thread, against the same module in eager PyTorch with one thread, on the same inputs.
Medians over repeats of --steps calls, then:

    onnx ms per step: <value>            (target <= 0.5 ms: 2.5 % of the 20 ms step at 50 Hz)
    ratio eager/onnx: <value>

and the same for the whole ``StudentPolicy.act`` of a run directory (history kept, numpy in
and out), with its ONNX export against eager PyTorch: what tawbc-eval and tawbc-collect pay
per step when a student drives.

Usage: python benchmarks/inference.py [--steps 2000] [--repeats 5]
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from distill.cli import export_onnx
from distill.networks import Student, StudentConfig
from distill.policy import MODEL_FILE, ONNX_FILE, RUN_FILE, StudentPolicy, save_student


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
    tmp_dir = tempfile.TemporaryDirectory()
    run = Path(tmp_dir.name)
    save_student(student, run / MODEL_FILE)
    (run / RUN_FILE).write_text(json.dumps({"student": student.cfg.as_json()}))
    path = run / ONNX_FILE
    export_onnx(student, path)
    opts = ort.SessionOptions()
    opts.intra_op_num_threads, opts.inter_op_num_threads = 1, 1
    sess = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
    policies = {"onnx": StudentPolicy.from_run_dir(run), "eager": StudentPolicy(student)}
    assert policies["onnx"]._session is not None
    obs = {"proprio": inputs["proprio"], "extero": inputs["extero"]}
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

    def time_policy(policy):
        policy.reset(1)
        start = time.perf_counter()
        for _ in range(args.steps):
            policy.act(obs, [{}])
        return (time.perf_counter() - start) / args.steps

    time_onnx(), time_eager(), [time_policy(p) for p in policies.values()]  # warm-up
    onnx, eager, act = [], [], {name: [] for name in policies}
    for _ in range(args.repeats):
        onnx.append(time_onnx())
        eager.append(time_eager())
        for name, policy in policies.items():
            act[name].append(time_policy(policy))
    m_onnx, m_eager = statistics.median(onnx), statistics.median(eager)
    m_act = {name: statistics.median(v) for name, v in act.items()}
    print(f"batch 1, one thread, {args.steps} steps x {args.repeats} repeats (medians)")
    print(f"{'':8s} {'ms/step':>9s}")
    print(f"{'onnx':8s} {m_onnx * 1e3:9.4f}")
    print(f"{'eager':8s} {m_eager * 1e3:9.4f}")
    print(f"onnx ms per step: {m_onnx * 1e3:.4f}")
    print(f"ratio eager/onnx: {m_eager / m_onnx:.2f}")
    print(f"StudentPolicy.act ms per step: onnx {m_act['onnx'] * 1e3:.4f}, eager {m_act['eager'] * 1e3:.4f}")
    print(f"ratio StudentPolicy.act eager/onnx: {m_act['eager'] / m_act['onnx']:.2f}")
    tmp_dir.cleanup()


if __name__ == "__main__":
    main()
