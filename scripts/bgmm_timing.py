#!/usr/bin/env python3
"""Time scikit-learn's BayesianGaussianMixture on the data of carvec's mixture bench.

The same 124 x 120 data set (tests/fixtures/bgmm/promp_like_n124_d120.json) and the same
starts as `cargo bench --bench mixture`: from the family labels (one-hot responsibilities,
as in scripts/bgmm_reference.py) with 4 components, and from sklearn's default k-means
initialisation with 4 and 10 components. Prints, per fit, the best of `--repeat` means of
`--number` fits (timeit's recommended statistic) in milliseconds, in wall time and in process
CPU time (`time.process_time`, which on a loaded machine measures the work rather than the
other processes; it counts every BLAS thread, so pin one with OPENBLAS_NUM_THREADS=1).

Usage: python3 scripts/bgmm_timing.py [--number 20] [--repeat 5]
"""

import argparse
import json
import os
import time
import timeit
import warnings

import numpy as np
import sklearn
from sklearn.mixture import BayesianGaussianMixture

from bgmm_reference import LabelInitBGMM

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURE = os.path.join(HERE, "..", "tests", "fixtures", "bgmm", "promp_like_n124_d120.json")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--number", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    with open(FIXTURE) as f:
        doc = json.load(f)
    x = np.array(doc["X"])
    labels = np.array(doc["init_labels"])
    warnings.simplefilter("ignore")

    def from_labels():
        m = LabelInitBGMM(n_components=4, covariance_type="full")
        m.init_labels = labels
        m.fit(x)

    def kmeans(k):
        return lambda: BayesianGaussianMixture(
            n_components=k, covariance_type="full", random_state=0
        ).fit(x)

    print(f"sklearn {sklearn.__version__}, numpy {np.__version__}, X {x.shape}")
    for name, fn in [
        ("from_labels_k4", from_labels),
        ("kmeans_k4", kmeans(4)),
        ("kmeans_k10", kmeans(10)),
    ]:
        wall = timeit.repeat(fn, number=args.number, repeat=args.repeat)
        cpu = timeit.repeat(
            fn, number=args.number, repeat=args.repeat, timer=time.process_time
        )
        print(
            f"{name}: {min(wall) / args.number * 1e3:.2f} ms per fit (wall), "
            f"{min(cpu) / args.number * 1e3:.2f} ms (cpu)"
        )


if __name__ == "__main__":
    main()
