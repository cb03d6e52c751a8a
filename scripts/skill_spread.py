#!/usr/bin/env python3
"""Compare a skill library's spread with its demonstrations' own, at one phase.

`carvec explain --samples` draws paths from each cut's conditioned posterior, whose
covariance comes from the library's component covariance: the mixture's posterior point
estimate (scikit-learn's `covariances_`, the Wishart scale over its degrees of freedom),
which blends each skill's own scatter with the prior (the whole set's covariance). This
prints, per skill and state DoF, the standard deviation of the state `phi(z)^T w` at the
middle of the skill's cutting segment: over the skill's demonstrations (their regressed
weights, from `carvec learn --export-weights`) and under the library's covariance
(`phi^T Sigma phi`). Position DoFs in mm, rotation DoFs (quaternion log) unitless.

Usage (docs/simulation.md, "Uncertainty"):
    carvec learn stdlib/demos/synthetic -o k.json --export-weights w.csv
    python3 scripts/skill_spread.py k.json w.csv
"""

import csv
import json
import math
import sys


def basis_row(z, count, width):
    """The normalised Gaussian basis row at phase z (centres l / (count - 1))."""
    centres = [l / (count - 1) for l in range(count)]
    g = [math.exp(-((z - c) ** 2) / (2 * width)) for c in centres]
    s = sum(g)
    return [v / s for v in g]


def main(library_path, weights_path):
    lib = json.load(open(library_path))
    count, width = lib["basis"]["count"], lib["basis"]["width"]
    layout = lib["state_layout"]
    rows = list(csv.DictReader(open(weights_path)))
    print("skill            n  dof  demonstrations  library  ratio")
    for comp in lib["components"]:
        name = comp["name"]
        weights = [
            [float(r["w%d" % i]) for i in range(count * len(layout))]
            for r in rows
            if r["skill"] == name
        ]
        n = len(weights)
        phi = basis_row((comp["cut_start"] + comp["cut_end"]) / 2, count, width)
        cov = comp["covariance"]
        for d, dof in enumerate(layout):
            at = [sum(p * w[d * count + l] for l, p in enumerate(phi)) for w in weights]
            mean = sum(at) / n
            demo = math.sqrt(sum((v - mean) ** 2 for v in at) / (n - 1))
            model = math.sqrt(
                sum(
                    phi[a] * phi[b] * cov[d * count + a][d * count + b]
                    for a in range(count)
                    for b in range(count)
                )
            )
            unit = 1e3 if dof.startswith("p") else 1.0
            print(
                "%-15s %3d  %-3s  %14.4f  %7.4f  %5.2f"
                % (name, n, dof, demo * unit, model * unit, model / demo)
            )


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
