//! Normally graded inflow, section 6 (in progress).
