//! Finite-volume solver (placeholder until the solver lands).
