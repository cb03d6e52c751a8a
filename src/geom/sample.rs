//! Sampling a cut into observations at equal arc length, and its local frame.
