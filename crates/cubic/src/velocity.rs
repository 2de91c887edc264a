//! Velocity profiles, section 6.4 (in progress).
