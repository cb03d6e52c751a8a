#!/usr/bin/env python3
"""Reference fits of scikit-learn's BayesianGaussianMixture for carvec's parity tests.

Writes one JSON file per data set into tests/fixtures/bgmm/: the input X, the initial
labels, the hyperparameters, and sklearn's outputs (weights_, means_, covariances_,
mean_precision_, degrees_of_freedom_, weight_concentration_, lower_bound_, the
per-iteration lower_bounds_, n_iter_, converged_, predict_proba and score_samples on X).

sklearn has no public "start from these labels" option, so the fit is started the way
sklearn's own initialisation ends: `_initialize(X, resp)` with one-hot responsibilities
(see LabelInitBGMM below). Everything after that is sklearn's unmodified EM loop.

X is rounded to 7 significant digits *before* fitting, so the short decimals in the file
are exactly the data sklearn saw; outputs are written with full (round-trip) precision.
For large D the covariances are not written in full (that would be megabytes); the file
holds their diagonals, their products with two fixed probe vectors and their log
determinants instead (see `summarise_cov`).

Usage: python3 scripts/bgmm_reference.py   (from the repository root)
"""

import json
import os
import platform
import sys

import numpy as np
import scipy
import sklearn
from sklearn.mixture import BayesianGaussianMixture

OUT = os.path.join(os.path.dirname(__file__), "..", "tests", "fixtures", "bgmm")
FULL_COV_MAX_D = 20


class LabelInitBGMM(BayesianGaussianMixture):
    """BGMM whose initial responsibilities are the one-hot encoding of given labels."""

    init_labels = None

    def _initialize_parameters(self, X, random_state, xp=None):
        n_samples = X.shape[0]
        resp = np.zeros((n_samples, self.n_components), dtype=X.dtype)
        resp[np.arange(n_samples), self.init_labels] = 1.0
        self._initialize(X, resp)


def round_sig(x, sig=7):
    """Round every entry to `sig` significant digits (exact decimals in the JSON)."""
    x = np.asarray(x, dtype=np.float64)
    out = np.array([float(f"{v:.{sig - 1}e}") for v in x.ravel()])
    return out.reshape(x.shape)


def probes(d):
    """Two fixed probe vectors: all ones and an alternating, growing pattern."""
    u = np.ones(d)
    v = np.array([(-1.0) ** i * (1.0 + i / d) for i in range(d)])
    return u, v


def summarise_cov(cov):
    d = cov.shape[-1]
    u, v = probes(d)
    return {
        "diagonal": [np.diag(c).tolist() for c in cov],
        "times_probe_ones": [(c @ u).tolist() for c in cov],
        "times_probe_alternating": [(c @ v).tolist() for c in cov],
        "log_det": [float(np.linalg.slogdet(c)[1]) for c in cov],
    }


def blobs(rng, centers, scales, counts):
    xs, ys = [], []
    for k, (c, s, n) in enumerate(zip(centers, scales, counts)):
        c = np.asarray(c, dtype=float)
        xs.append(c + s * rng.standard_normal((n, c.size)))
        ys += [k] * n
    return np.vstack(xs), np.array(ys)


def promp_like(rng, n_per, d, spread=1.0):
    """Smooth, correlated vectors like ProMP weights: per family a smooth mean curve, plus
    a few smooth random modes and a little white noise (rank-deficient-ish covariance)."""
    t = np.linspace(0.0, 1.0, d)
    xs, ys = [], []
    for k, n in enumerate(n_per):
        mean = np.sin((k + 1) * np.pi * t) * 0.03 + 0.01 * k * t
        modes = np.array([np.cos((j + 1) * np.pi * t + k) for j in range(5)]) * 0.004
        coef = rng.standard_normal((n, 5)) * spread
        noise = 0.0005 * rng.standard_normal((n, d))
        xs.append(mean + coef @ modes + noise)
        ys += [k] * n
    return np.vstack(xs), np.array(ys)


def cases():
    rng = np.random.default_rng(20261214)
    out = []

    x, y = blobs(rng, [[0, 0], [8, 0], [0, 8]], [1.0, 0.7, 1.2], [30, 25, 35])
    out.append(("separated_2d", x, y, dict(n_components=3)))

    x, y = blobs(rng, [[0, 0, 0], [1.5, 1.0, 0.5]], [1.0, 1.2], [45, 35])
    out.append(("overlapping_3d", x, y, dict(n_components=2)))

    x, y = blobs(rng, [[-2.0], [2.5]], [0.8, 1.1], [30, 20])
    out.append(("one_dimensional", x, y, dict(n_components=2)))

    x, _ = blobs(rng, [[0, 0], [6, 6]], [1.0, 1.0], [40, 40])
    y = rng.integers(0, 6, size=x.shape[0])
    out.append(("more_components_than_clusters", x, y, dict(n_components=6, max_iter=300)))

    x, y = blobs(rng, [[0, 0, 0], [1.0, 0.5, 0.0]], [1.0, 1.0], [50, 50])
    y = rng.integers(0, 3, size=x.shape[0])
    out.append(("not_converged", x, y, dict(n_components=3, max_iter=4)))

    x, y = promp_like(rng, [12, 8], 60)
    out.append(("fewer_samples_than_dims_n20_d60", x, y, dict(n_components=2)))

    x, y = promp_like(rng, [25, 25, 39, 35], 120)
    out.append(("promp_like_n124_d120", x, y, dict(n_components=4)))

    x, y = promp_like(rng, [25, 25, 39, 35], 120)
    y6 = y.copy()
    y6[::7] = 4
    y6[3::11] = 5
    out.append(("promp_like_n124_d120_k6", x, y6, dict(n_components=6)))

    x, y = blobs(rng, [[0, 0], [5, 1]], [1.0, 0.8], [25, 20])
    y = np.where(y == 1, 3, 0)
    out.append(("unused_labels_start_from_prior", x, y, dict(n_components=4)))

    x, y = blobs(rng, [[0, 0, 0, 0], [4, 0, 0, 1]], [1.0, 0.6], [30, 30])
    out.append(
        (
            "custom_priors_dirichlet_distribution",
            x,
            y,
            dict(
                n_components=3,
                weight_concentration_prior_type="dirichlet_distribution",
                weight_concentration_prior=0.5,
                mean_precision_prior=0.3,
                mean_prior=[1.0, 0.0, 0.5, 0.0],
                degrees_of_freedom_prior=6.5,
                covariance_prior=(np.eye(4) * 0.5 + 0.1).tolist(),
                reg_covar=1e-4,
                tol=1e-6,
            ),
        )
    )
    return out


def fit(name, x, labels, params):
    x = round_sig(x)
    labels = np.asarray(labels, dtype=int)
    k = params["n_components"]
    # A label that is never used would still be a valid start; keep them all in range.
    assert labels.min() >= 0 and labels.max() < k
    model = LabelInitBGMM(covariance_type="full", **params)
    model.init_labels = labels
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model.fit(x)
    d = x.shape[1]
    wc = model.weight_concentration_
    if model.weight_concentration_prior_type == "dirichlet_process":
        wc_json = {"alpha": wc[0].tolist(), "beta": wc[1].tolist()}
    else:
        wc_json = {"concentration": wc.tolist()}
    expected = {
        "weights_": model.weights_.tolist(),
        "means_": model.means_.tolist(),
        "mean_precision_": model.mean_precision_.tolist(),
        "degrees_of_freedom_": model.degrees_of_freedom_.tolist(),
        "weight_concentration_": wc_json,
        "lower_bound_": float(model.lower_bound_),
        "lower_bounds_": [float(v) for v in model.lower_bounds_],
        "n_iter_": int(model.n_iter_),
        "converged_": bool(model.converged_),
        "predict_proba": model.predict_proba(x).tolist(),
        "score_samples": model.score_samples(x).tolist(),
        "predict": model.predict(x).tolist(),
    }
    if d <= FULL_COV_MAX_D:
        expected["covariances_"] = model.covariances_.tolist()
    else:
        expected["covariances_summary"] = summarise_cov(model.covariances_)
    doc = {
        "name": name,
        "generator": "scripts/bgmm_reference.py",
        "versions": {
            "python": platform.python_version(),
            "sklearn": sklearn.__version__,
            "numpy": np.__version__,
            "scipy": scipy.__version__,
        },
        "params": params,
        "n_samples": int(x.shape[0]),
        "n_features": int(d),
        "X": x.tolist(),
        "init_labels": labels.tolist(),
        "expected": expected,
    }
    path = os.path.join(OUT, f"{name}.json")
    with open(path, "w") as f:
        json.dump(doc, f, allow_nan=False, separators=(",", ":"))
        f.write("\n")
    print(
        f"{name}: n_iter={model.n_iter_} converged={model.converged_} "
        f"lb={model.lower_bound_:.6f} weights={np.round(model.weights_, 3)} "
        f"({os.path.getsize(path) // 1024} KiB)",
        file=sys.stderr,
    )


def main():
    os.makedirs(OUT, exist_ok=True)
    for name, x, labels, params in cases():
        fit(name, x, labels, params)


if __name__ == "__main__":
    main()
