//! segflux-track: wave-front tracking for the steady segregation equation (4.3) of Gajjar &
//! Gray (2014),
//!
//! ```text
//! d(phi)/d(xi) + d(-S_r F(phi))/d(psi) = 0,   0 <= psi <= 1,
//! ```
//!
//! with xi as time and psi as space (section 4), for any flux of class (2.13) and any inflow
//! profile phi(0, psi). Following Dafermos (1972) and Holden & Risebro ("Front Tracking for
//! Hyperbolic Conservation Laws", ch. 2):
//!
//! 1. F is replaced by its piecewise-linear interpolant F_delta on nodes of spacing at most
//!    delta ([`pl`]; uniform nodes, the choice is argued there);
//! 2. the inflow is projected onto node values, keeping its mass exactly ([`inflow`]);
//! 3. every jump of the projected data is a Riemann problem of F_delta, solved exactly by the
//!    convex/concave hull of the nodes: finitely many straight fronts, each moving at its
//!    Rankine-Hugoniot speed (4.9);
//! 4. adjacent fronts that approach each other collide; collisions are taken in xi order
//!    from a priority queue, and each is a new Riemann problem of F_delta at the collision
//!    point (all fronts that meet there at that xi take part: simultaneous collisions);
//! 5. until xi-end. The result is the exact entropy solution for F_delta and the projected
//!    data, so the mass is conserved to rounding; as delta -> 0 it converges to the entropy
//!    solution for F in L1 at rate O(delta) for data of bounded variation (Lucier 1986).
//!
//! # The no-flux walls need no code
//! **Claim.** For F(0) = F(1) = 0 and F >= 0 on [0, 1] (class (2.13)), the layer problem with
//! the no-flux conditions (2.21) is the Cauchy problem on the whole psi-line with the ghost
//! pure phases phi = 1 for psi < 0 and phi = 0 for psi > 1.
//!
//! **Proof.** Let g = -S_r F, so g <= 0 on [0, 1] and g(0) = g(1) = 0. (i) A Riemann problem
//! at the base has the ghost 1 below and some u in [0, 1] above. As 1 > u its solution is
//! read off the upper concave envelope G of g on [u, 1], traversed from 1 down to u, with
//! speeds increasing. The slowest wave leaves the state 1 with the slope of G at 1: if G
//! follows g there (a fan), that slope is g'(1) = -S_r F'(1) >= 0, since F >= 0 falls to
//! F(1) = 0; if G is a chord from some p in [u, 1) to 1, its slope is (0 - g(p))/(1 - p) >= 0.
//! So no wave has negative speed: nothing enters psi < 0, the ghost stays exactly 1, and
//! the trace at psi = 0+ is either 1 (slowest speed > 0) or u = p = 0 (a chord of slope 0
//! needs g(p) = 0, i.e. p = 0: the standing shock 1 | 0, the wall itself as a front of speed
//! zero). Either way the flux through the wall, -S_r F(trace), is zero: the no-flux
//! condition (2.21) holds, and the mass in [0, 1] is conserved. (ii) At the surface, u below
//! and the ghost 0 above: the upper concave envelope of g on [0, u], traversed from u down
//! to 0; the fastest wave reaches 0 with the slope of G at 0, which is g'(0) = -S_r F'(0)
//! <= 0 (F >= 0 rises from F(0) = 0) or a chord slope (g(q) - 0)/q <= 0. (iii) Every later
//! interaction at a wall is again such a Riemann problem with the ghost state on its outer
//! side, so (i)-(ii) apply for all xi. (iv) F_delta interpolates F at the nodes 0 and 1 and
//! is >= 0, so all of this holds for F_delta exactly. The argument fails only for a flux
//! negative somewhere in (0, 1) or non-zero at a pure phase, which (2.13) excludes and
//! [`segflux_generic::validate`] rejects. QED.
//!
//! The test `walls_are_never_crossed` checks the consequence in every run of the test suite
//! (no front ever outside [0, 1], mass conserved), and `wall_riemann_problems_move_inward`
//! checks (i)-(ii) for every node state of several fluxes, for F_delta and for the smooth
//! solver of segflux-generic.
//!
//! # Topology: what a consumer can rely on
//! Every [`Front`] records the [`Event`] that created it (`created_by`: an initial Riemann
//! problem at xi = 0, or an interaction) and the interaction that ended it (`ended_by`,
//! `None` if it reaches xi-end); an event's outgoing fronts are a contiguous range of ids.
//! Fronts are grouped ([`Group`]): the steps out of one Riemann problem form a centred fan;
//! a shock front continues, through each interaction, the lineage of the widest incoming
//! shock (one curved shock or semi-shock); steps emitted next to a continued shock form
//! that shock's non-centred fan on that side. Guaranteed: the partition into groups and the
//! created/ended links are exact for F_delta; a group approximates one wave of the solution
//! for F, and its extent (first/last front, the lineage's path) converges to that wave's as
//! delta -> 0. Not guaranteed: that a smooth wave of F is always one group (a fan that is
//! crossed by a shock continues as a non-centred fan group).
//!
//! ```
//! use segflux_generic::Inflow;
//! let flux = segflux_generic::load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
//! let sol = segflux_track::solve(&flux, 0.5, &Inflow::Graded { psi_a: 0.5 }, 1.0 / 64.0, 2.0)
//!     .unwrap();
//! assert!((sol.mass_at(2.0).unwrap() - 0.5).abs() < 1e-14);
//! ```
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod error;
pub mod inflow;
pub mod pl;
pub mod solve;

pub use error::{Error, Result};
pub use solve::{
    node_intervals, solve_capped, Event, Front, FrontKind, Group, GroupKind, ProfilePiece,
    TrackSolution, DELTA_MAX, MASS_STATIONS, MAX_COUNT, MERGE_TOL,
};

/// Front tracking of (4.3) for `inflow` up to `xi_end`, with F_delta on nodes of spacing at
/// most `delta` in (0, 0.1]: the library entry point ([`solve_capped`] takes a lower cap
/// on fronts and interactions than [`MAX_COUNT`]).
///
/// The layer 0 <= psi <= 1 is the whole line with ghost states phi = 1 below psi = 0 and
/// phi = 0 above psi = 1 (see the crate docs for why the no-flux walls need nothing else).
pub fn solve<F: segflux_generic::Flux + ?Sized>(
    flux: &F,
    sr: f64,
    inflow: &segflux_generic::Inflow,
    delta: f64,
    xi_end: f64,
) -> Result<TrackSolution> {
    solve_capped(flux, sr, inflow, delta, xi_end, MAX_COUNT)
}

#[cfg(test)]
mod tests;
