//! Probabilistic movement primitives: basis functions, weights, trajectory distributions.
