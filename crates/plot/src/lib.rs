//! Figures of segregation solutions (placeholder until the plotting crate lands).
