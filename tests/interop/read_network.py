"""Load a network dmp wrote as safetensors with the `safetensors` package
and run it in NumPy: the outputs must be dmp's own for the same inputs.

    python read_network.py NETWORK.safetensors CASES.json

CASES.json: {"inputs": [[...], ...], "outputs": [[...], ...]} (raw inputs,
before the normalisation the file carries; dmp's outputs).
"""
import json
import sys

import numpy as np
from safetensors import safe_open
from safetensors.numpy import load_file

ACTIVATIONS = {
    "logistic": lambda z: 1.0 / (1.0 + np.exp(-z)),
    "tanh": np.tanh,
    "relu": lambda z: np.maximum(z, 0.0),
    "linear": lambda z: z,
}


def main(path, cases_path):
    tensors = load_file(path)
    with safe_open(path, "np") as f:
        meta = f.metadata()
    sizes = [int(s) for s in meta["sizes"].split(",")]
    acts = meta["activations"].split(",")
    assert len(acts) == len(sizes) - 1, (sizes, acts)
    lo, hi = tensors["inputs.min"], tensors["inputs.max"]
    cases = json.load(open(cases_path))
    worst = 0.0
    for x, want in zip(cases["inputs"], cases["outputs"]):
        x = np.asarray(x, dtype=np.float64)
        span = hi - lo
        a = np.where(span > 0, (x - lo) / np.where(span > 0, span, 1.0), 0.0)
        for l in range(1, len(sizes)):
            w = tensors[f"layers.{l}.weight"]
            b = tensors[f"layers.{l}.bias"]
            assert w.shape == (sizes[l], sizes[l - 1]), (l, w.shape)
            assert f"layers.{l}.recurrent" not in tensors, "a feed-forward check"
            a = ACTIVATIONS[acts[l - 1]](w @ a + b)
        want = np.asarray(want)
        err = np.max(np.abs(a - want) / np.maximum(np.abs(want), 1e-300))
        worst = max(worst, float(err))
    print(f"safetensors: {meta['name']} {meta['sizes']} reproduced on {len(cases['inputs'])} inputs, worst relative error {worst:.2e}")
    if worst > 1e-12:
        sys.exit(f"outputs differ from dmp's by {worst:.2e}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
