//! The front tracker: fronts of F_delta moved at their Rankine-Hugoniot speeds, collisions
//! resolved in xi order as new Riemann problems of F_delta.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

use segflux_generic::Flux;
use segflux_generic::Inflow;

use crate::error::{Error, Result};
use crate::inflow::{inflow_layers, project, NodeLayer};
use crate::pl::{FluxDelta, RiemannFront};

/// Largest delta accepted: coarser node sets do not resolve the flux's shape.
pub const DELTA_MAX: f64 = 0.1;
/// Cap on the number of fronts created and on the number of interactions: a run that
/// reaches it stops with [`Error::TooMany`] instead of exhausting memory or time (10^7 fronts
/// are ~0.6 GB of history).
pub const MAX_COUNT: usize = 10_000_000;
/// Fronts within this distance in psi of a collision point at the collision's xi take part
/// in it (simultaneous collisions): each front's position is computed from its own origin,
/// so exact coincidences differ by a few ulps (~1e-15) of the domain length; 1e-12 leaves
/// room for long chains of interactions and is far below any length the tracking resolves
/// (delta^2 = 6e-8 at delta = 1/4096).
pub const MERGE_TOL: f64 = 1e-12;

/// No front / no event.
const NONE: u32 = u32::MAX;

/// What a front is, by its jump in F_delta's nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrontKind {
    /// A jump over one node interval: one step of a fan's staircase.
    Step,
    /// A jump over several node intervals: a shock of F_delta.
    Shock,
}

/// One straight front of the tracked solution.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Front {
    /// Where it starts.
    pub xi0: f64,
    /// Its position at `xi0`.
    pub psi0: f64,
    /// d(psi)/d(xi) = -S_r (jump of F_delta) / (jump of phi), (4.9).
    pub speed: f64,
    /// The state below (lower psi).
    pub below: f64,
    /// The state above.
    pub above: f64,
    /// Where it ends (an interaction), or infinity if it reaches the end of the run.
    pub xi1: f64,
    /// The event (initial Riemann problem or interaction) that created it.
    pub created_by: u32,
    /// The interaction that ended it, if any.
    pub ended_by: Option<u32>,
    /// The group (one smooth wave) it belongs to.
    pub group: u32,
    /// Step or shock.
    pub kind: FrontKind,
}

impl Front {
    /// Position at xi.
    pub fn psi_at(&self, xi: f64) -> f64 {
        self.psi0 + self.speed * (xi - self.xi0)
    }
}

/// An event: a Riemann problem of the initial data (at xi = 0) or an interaction.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Event {
    /// xi of the event.
    pub xi: f64,
    /// psi of the event.
    pub psi: f64,
    /// Number of fronts that end here (0 for an initial Riemann problem).
    pub fronts_in: u32,
    /// Number of fronts created here; they are `first_out .. first_out + fronts_out`.
    pub fronts_out: u32,
    /// Index of the first front created here.
    pub first_out: u32,
}

/// What smooth wave a group of fronts approximates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GroupKind {
    /// Consecutive steps out of one Riemann problem: a centred fan.
    CentredFan,
    /// Steps emitted on one side of one shock lineage over successive interactions: a
    /// non-centred fan next to a semi-shock (like (6.19)).
    NonCentredFan,
    /// One shock through successive interactions (the lineage of the widest jump): a
    /// possibly curved shock or semi-shock.
    Shock,
}

/// A group of fronts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Group {
    /// What it approximates.
    pub kind: GroupKind,
    /// Number of fronts in it.
    pub fronts: u32,
}

/// The tracked solution: the full history of fronts, events and groups up to `xi_end`.
#[derive(Debug, Clone)]
pub struct TrackSolution {
    /// The piecewise-linear flux.
    pub flux_delta: FluxDelta,
    /// Every front, in order of creation.
    pub fronts: Vec<Front>,
    /// Every event, in order of xi (initial Riemann problems first).
    pub events: Vec<Event>,
    /// The groups, indexed by `Front::group`.
    pub groups: Vec<Group>,
    /// Number of interactions (events after the initial Riemann problems).
    pub interactions: usize,
    /// End of the run.
    pub xi_end: f64,
    /// Mass of the inflow, the integral of phi over psi in [0, 1].
    pub mass_inflow: f64,
    /// The projected inflow.
    pub initial: Vec<NodeLayer>,
}

/// A pending collision of adjacent fronts `a` (below) and `b` (above).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pending {
    xi: f64,
    a: u32,
    b: u32,
}

impl Eq for Pending {}

impl Ord for Pending {
    fn cmp(&self, o: &Self) -> Ordering {
        // Min-heap on xi (BinaryHeap is a max-heap), ties by front ids for determinism.
        o.xi.total_cmp(&self.xi)
            .then_with(|| o.a.cmp(&self.a))
            .then_with(|| o.b.cmp(&self.b))
    }
}

impl PartialOrd for Pending {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Memory of one node of F_delta: its value (8 bytes), the two vertex links and the two
/// run ends (4 x 4 bytes), and a hull slot in the Riemann solves (4 bytes), rounded up.
const BYTES_PER_NODE: u128 = 32;

/// The node count N = ceil(1 / delta) for a validated delta. A delta so small that the
/// nodes would not fit in [`segflux_generic::input::MAX_REQUEST_BYTES`] (below about
/// 1.5e-8) is refused before anything is allocated, with the count and the bytes.
pub fn node_intervals(delta: f64) -> Result<u32> {
    if !(delta > 0.0 && delta <= DELTA_MAX) {
        return Err(Error::BadDelta { value: delta });
    }
    // 1/delta rounded up, tolerating the rounding of 1/(1/N).
    let n = ((1.0 / delta) * (1.0 - 4.0 * f64::EPSILON)).ceil();
    // `as u128` saturates, so even 1/5e-324 gives a count the check refuses; every count
    // it lets through is below 2^26 and fits in u32.
    segflux_generic::input::check_memory(
        "delta nodes",
        (n as u128).saturating_add(1),
        BYTES_PER_NODE,
    )?;
    Ok(n as u32)
}

/// [`crate::solve()`] with a cap on fronts and interactions below [`MAX_COUNT`] (a caller with
/// a time or memory budget); the cap is clamped to at most [`MAX_COUNT`].
pub fn solve_capped<F: Flux + ?Sized>(
    flux: &F,
    sr: f64,
    inflow: &Inflow,
    delta: f64,
    xi_end: f64,
    cap: usize,
) -> Result<TrackSolution> {
    let n = node_intervals(delta)?;
    if !(sr.is_finite() && sr > 0.0) {
        return Err(Error::BadSr { value: sr });
    }
    if !(xi_end.is_finite() && xi_end >= 0.0) {
        return Err(Error::BadXiEnd { value: xi_end });
    }
    segflux_generic::validate(flux)?;
    let layers = inflow_layers(inflow, n)?;
    let mass_inflow = layers.iter().map(|(a, b, v)| (b - a) * v).sum();
    let initial = project(&layers, n);
    let fd = FluxDelta::new(flux, sr, n);
    let mut t = Tracker::new(fd, xi_end);
    t.cap = cap.min(MAX_COUNT);
    t.run(initial, mass_inflow)
}

/// Scratch and state of one run.
struct Tracker {
    fd: FluxDelta,
    xi_end: f64,
    fronts: Vec<Front>,
    below: Vec<u32>,
    above: Vec<u32>,
    prev: Vec<u32>,
    next: Vec<u32>,
    events: Vec<Event>,
    groups: Vec<Group>,
    /// Non-centred fan groups by (shock group, emitted above?).
    fan_of_shock: HashMap<(u32, bool), u32>,
    heap: BinaryHeap<Pending>,
    scratch: Vec<RiemannFront>,
    hull: Vec<u32>,
    /// Number of initial Riemann problems (the events before the first interaction).
    initial_events: usize,
    /// Cap on fronts and on interactions.
    cap: usize,
}

impl Tracker {
    fn new(fd: FluxDelta, xi_end: f64) -> Self {
        Tracker {
            fd,
            xi_end,
            fronts: Vec::new(),
            below: Vec::new(),
            above: Vec::new(),
            prev: Vec::new(),
            next: Vec::new(),
            events: Vec::new(),
            groups: Vec::new(),
            fan_of_shock: HashMap::new(),
            heap: BinaryHeap::new(),
            scratch: Vec::new(),
            hull: Vec::new(),
            initial_events: 0,
            cap: MAX_COUNT,
        }
    }

    fn new_group(&mut self, kind: GroupKind) -> u32 {
        self.groups.push(Group { kind, fronts: 0 });
        (self.groups.len() - 1) as u32
    }

    /// Solve the Riemann problem (l below, r above) at (xi, psi) as event `ev`; `inherit`
    /// is the shock group continued through this event, if any. Returns the new front ids
    /// (a contiguous range), not yet linked; [`Error::TooMany`] before building any when
    /// they would take the fronts past the cap.
    ///
    /// `single` says the answer is known to be the one front l | r (see `run`), which skips
    /// the hull.
    #[allow(clippy::too_many_arguments)]
    fn emit(
        &mut self,
        l: u32,
        r: u32,
        xi: f64,
        psi: f64,
        ev: u32,
        inherit: Option<u32>,
        single: bool,
    ) -> Result<(u32, u32)> {
        let mut out = std::mem::take(&mut self.scratch);
        out.clear();
        if single {
            out.push(RiemannFront {
                below: l,
                above: r,
                speed: self.fd.speed(l, r),
            });
        } else {
            self.fd.riemann(l, r, &mut out, &mut self.hull);
        }
        // The cap before the fronts are built: one Riemann problem of F_delta can emit a
        // front per node interval (a fan over the whole range at delta = 1e-7 is 10^7).
        let count = self.fronts.len() + out.len();
        if count > self.cap {
            return Err(Error::TooMany {
                what: "fronts",
                count,
                limit: self.cap,
                xi,
            });
        }
        let first = self.fronts.len() as u32;
        // The widest shock continues the incoming lineage.
        let widest = out
            .iter()
            .enumerate()
            .filter(|(_, f)| f.below.abs_diff(f.above) > 1)
            .max_by_key(|(_, f)| f.below.abs_diff(f.above))
            .map(|(i, _)| i);
        let mut run_group: Option<u32> = None;
        for (i, f) in out.iter().enumerate() {
            let step = f.below.abs_diff(f.above) == 1;
            let group = if !step {
                run_group = None;
                match (Some(i) == widest, inherit) {
                    (true, Some(g)) => g,
                    _ => self.new_group(GroupKind::Shock),
                }
            } else if let (Some(g), Some(w)) = (inherit, widest) {
                // Steps next to the continued shock: its non-centred fan on that side.
                let above = i > w;
                let key = (g, above);
                match self.fan_of_shock.get(&key) {
                    Some(&fg) => fg,
                    None => {
                        let fg = self.new_group(GroupKind::NonCentredFan);
                        self.fan_of_shock.insert(key, fg);
                        fg
                    }
                }
            } else {
                match run_group {
                    Some(g) => g,
                    None => {
                        let g = self.new_group(GroupKind::CentredFan);
                        run_group = Some(g);
                        g
                    }
                }
            };
            self.groups[group as usize].fronts += 1;
            self.fronts.push(Front {
                xi0: xi,
                psi0: psi,
                speed: f.speed,
                below: self.fd.phi(f.below),
                above: self.fd.phi(f.above),
                xi1: f64::INFINITY,
                created_by: ev,
                ended_by: None,
                group,
                kind: if step {
                    FrontKind::Step
                } else {
                    FrontKind::Shock
                },
            });
            self.below.push(f.below);
            self.above.push(f.above);
            self.prev.push(NONE);
            self.next.push(NONE);
        }
        let last = self.fronts.len() as u32;
        self.scratch = out;
        // Link the new fronts to each other.
        for id in first..last {
            if id > first {
                self.prev[id as usize] = id - 1;
            }
            if id + 1 < last {
                self.next[id as usize] = id + 1;
            }
        }
        Ok((first, last))
    }

    fn schedule(&mut self, a: u32, b: u32, now: f64) {
        if a == NONE || b == NONE {
            return;
        }
        let (fa, fb) = (&self.fronts[a as usize], &self.fronts[b as usize]);
        if fa.speed <= fb.speed {
            return;
        }
        let ca = fa.psi0 - fa.speed * fa.xi0;
        let cb = fb.psi0 - fb.speed * fb.xi0;
        let xi = ((cb - ca) / (fa.speed - fb.speed)).max(now);
        if xi <= self.xi_end {
            self.heap.push(Pending { xi, a, b });
        }
    }

    fn check_caps(&self, xi: f64) -> Result<()> {
        if self.fronts.len() > self.cap {
            return Err(Error::TooMany {
                what: "fronts",
                count: self.fronts.len(),
                limit: self.cap,
                xi,
            });
        }
        let interactions = self.events.len() - self.initial_events;
        if interactions > self.cap {
            return Err(Error::TooMany {
                what: "interactions",
                count: interactions,
                limit: self.cap,
                xi,
            });
        }
        Ok(())
    }

    fn run(mut self, initial: Vec<NodeLayer>, mass_inflow: f64) -> Result<TrackSolution> {
        let top = self.fd.intervals();
        // Initial Riemann problems: ghost 1 | first layer at psi = 0, between layers, last
        // layer | ghost 0 at psi = 1.
        let mut jumps: Vec<(f64, u32, u32)> = Vec::with_capacity(initial.len() + 1);
        let mut state = top;
        for l in &initial {
            if l.k != state {
                jumps.push((l.psi_lo, state, l.k));
            }
            state = l.k;
        }
        if state != 0 {
            jumps.push((1.0, state, 0));
        }
        let mut last_front = NONE;
        for &(psi, l, r) in &jumps {
            let ev = self.events.len() as u32;
            let (a, b) = self.emit(l, r, 0.0, psi, ev, None, false)?;
            self.events.push(Event {
                xi: 0.0,
                psi,
                fronts_in: 0,
                fronts_out: b - a,
                first_out: a,
            });
            if a < b {
                if last_front != NONE {
                    self.next[last_front as usize] = a;
                    self.prev[a as usize] = last_front;
                }
                last_front = b - 1;
            }
        }
        let initial_events = self.events.len();
        self.initial_events = initial_events;
        for id in 0..self.fronts.len() as u32 {
            let nx = self.next[id as usize];
            self.schedule(id, nx, 0.0);
        }
        self.check_caps(0.0)?;

        while let Some(p) = self.heap.pop() {
            let (a, b) = (p.a as usize, p.b as usize);
            if self.fronts[a].ended_by.is_some()
                || self.fronts[b].ended_by.is_some()
                || self.next[a] != p.b
            {
                continue; // stale
            }
            let xi = p.xi;
            let psi = 0.5 * (self.fronts[a].psi_at(xi) + self.fronts[b].psi_at(xi));
            // Everything meeting at this point now takes part (simultaneous collisions).
            let mut lo = p.a;
            while self.prev[lo as usize] != NONE {
                let q = self.prev[lo as usize];
                if (self.fronts[q as usize].psi_at(xi) - psi).abs() <= MERGE_TOL {
                    lo = q;
                } else {
                    break;
                }
            }
            let mut hi = p.b;
            while self.next[hi as usize] != NONE {
                let q = self.next[hi as usize];
                if (self.fronts[q as usize].psi_at(xi) - psi).abs() <= MERGE_TOL {
                    hi = q;
                } else {
                    break;
                }
            }
            let ev = self.events.len() as u32;
            let (l, r) = (self.below[lo as usize], self.above[hi as usize]);
            let outer_lo = self.prev[lo as usize];
            let outer_hi = self.next[hi as usize];
            // End the incoming fronts; the widest incoming shock's lineage continues.
            let mut count_in = 0u32;
            let mut widest: Option<(u32, u32)> = None; // (span, group)
            let mut id = lo;
            loop {
                let f = &mut self.fronts[id as usize];
                f.xi1 = xi;
                f.ended_by = Some(ev);
                count_in += 1;
                if f.kind == FrontKind::Shock {
                    let span = self.below[id as usize].abs_diff(self.above[id as usize]);
                    if widest.is_none_or(|(s, _)| span > s) {
                        widest = Some((span, f.group));
                    }
                }
                if id == hi {
                    break;
                }
                id = self.next[id as usize];
            }
            // Two fronts l | m and m | r with m strictly between l and r: each is one edge of
            // its own hull, so the nodes between l and m lie on the hull side of the chord
            // l-m, and those between m and r on that of m-r. They collide only if the first
            // is faster, which puts node m on the hull side of the chord l-r as well, so
            // every node between l and r is: the answer is the single front l | r (O(1)
            // instead of a hull over |r - l| nodes).
            let m = self.above[lo as usize];
            let single = self.next[lo as usize] == hi && (l < m && m < r || l > m && m > r);
            let (first, last) = self.emit(l, r, xi, psi, ev, widest.map(|(_, g)| g), single)?;
            self.events.push(Event {
                xi,
                psi,
                fronts_in: count_in,
                fronts_out: last - first,
                first_out: first,
            });
            if first < last {
                self.prev[first as usize] = outer_lo;
                self.next[(last - 1) as usize] = outer_hi;
                if outer_lo != NONE {
                    self.next[outer_lo as usize] = first;
                }
                if outer_hi != NONE {
                    self.prev[outer_hi as usize] = last - 1;
                }
                self.schedule(outer_lo, first, xi);
                self.schedule(last - 1, outer_hi, xi);
            } else {
                if outer_lo != NONE {
                    self.next[outer_lo as usize] = outer_hi;
                }
                if outer_hi != NONE {
                    self.prev[outer_hi as usize] = outer_lo;
                }
                self.schedule(outer_lo, outer_hi, xi);
            }
            self.check_caps(xi)?;
        }
        let interactions = self.events.len() - initial_events;
        Ok(TrackSolution {
            flux_delta: self.fd,
            fronts: self.fronts,
            events: self.events,
            groups: self.groups,
            interactions,
            xi_end: self.xi_end,
            mass_inflow,
            initial,
        })
    }
}

/// Stations at which [`TrackSolution::run_mass_drift`] measures the mass, uniform on
/// [0, xi_end]: 16 intervals catch a drift anywhere along a run whose fronts interact
/// at many stations, at the cost of 17 profiles.
pub const MASS_STATIONS: usize = 17;

/// phi in a profile at psi: on a front, the value above it.
fn phi_in_profile(prof: &[ProfilePiece], psi: f64) -> f64 {
    let k = prof.partition_point(|q| q.psi_hi <= psi);
    prof.get(k).or(prof.last()).map_or(0.0, |q| q.phi)
}

/// One piece of a profile: phi constant on [psi_lo, psi_hi].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfilePiece {
    /// Lower edge.
    pub psi_lo: f64,
    /// Upper edge.
    pub psi_hi: f64,
    /// The concentration.
    pub phi: f64,
}

impl TrackSolution {
    fn check_xi(&self, xi: f64, psi: f64) -> Result<()> {
        if !((0.0..=self.xi_end).contains(&xi) && (0.0..=1.0).contains(&psi)) {
            return Err(Error::BadPoint {
                xi,
                psi,
                xi_end: self.xi_end,
            });
        }
        Ok(())
    }

    /// The fronts alive at xi (xi0 <= xi < xi1, or ending exactly at xi_end), ascending in psi.
    pub fn fronts_at(&self, xi: f64) -> Vec<&Front> {
        let mut v: Vec<&Front> = self
            .fronts
            .iter()
            .filter(|f| f.xi0 <= xi && (xi < f.xi1 || (f.xi1.is_infinite())))
            .collect();
        v.sort_by(|a, b| a.psi_at(xi).total_cmp(&b.psi_at(xi)));
        v
    }

    /// The profile phi(xi, .) on [0, 1]: piecewise constant between the fronts.
    pub fn profile_at(&self, xi: f64) -> Result<Vec<ProfilePiece>> {
        self.check_xi(xi, 0.5)?;
        let mut out = Vec::new();
        let mut lo = 0.0;
        let mut state = 1.0; // the ghost below the base
        for f in self.fronts_at(xi) {
            let x = f.psi_at(xi).clamp(0.0, 1.0);
            if x > lo {
                out.push(ProfilePiece {
                    psi_lo: lo,
                    psi_hi: x,
                    phi: state,
                });
                lo = x;
            }
            state = f.above;
        }
        if lo < 1.0 {
            out.push(ProfilePiece {
                psi_lo: lo,
                psi_hi: 1.0,
                phi: state,
            });
        }
        Ok(out)
    }

    /// Averages of the profile at xi over cells with the given edges (ascending in [0, 1]):
    /// exact, the profile being piecewise constant.
    pub fn cell_averages(&self, xi: f64, edges: &[f64]) -> Result<Vec<f64>> {
        let prof = self.profile_at(xi)?;
        let mut out = Vec::with_capacity(edges.len().saturating_sub(1));
        let mut j = 0;
        for w in edges.windows(2) {
            let (a, b) = (w[0], w[1]);
            while j > 0 && prof[j].psi_lo > a {
                j -= 1;
            }
            while j + 1 < prof.len() && prof[j].psi_hi <= a {
                j += 1;
            }
            let mut sum = 0.0;
            let mut k = j;
            while k < prof.len() && prof[k].psi_lo < b {
                let overlap = prof[k].psi_hi.min(b) - prof[k].psi_lo.max(a);
                if overlap > 0.0 {
                    sum += overlap * prof[k].phi;
                }
                k += 1;
            }
            out.push(if b > a { sum / (b - a) } else { 0.0 });
        }
        Ok(out)
    }

    /// phi at (xi, psi); on a front, the value above it.
    pub fn phi_at(&self, xi: f64, psi: f64) -> Result<f64> {
        self.check_xi(xi, psi)?;
        let p = self.profile_at(xi)?;
        Ok(p.iter()
            .find(|q| psi < q.psi_hi)
            .or(p.last())
            .map_or(0.0, |q| q.phi))
    }

    /// The mass, the integral of phi over psi in [0, 1], at xi.
    pub fn mass_at(&self, xi: f64) -> Result<f64> {
        Ok(self
            .profile_at(xi)?
            .iter()
            .map(|q| (q.psi_hi - q.psi_lo) * q.phi)
            .sum())
    }

    /// Largest relative change of the mass from the inflow's over the stations `xi`.
    pub fn mass_drift(&self, stations: &[f64]) -> Result<f64> {
        let mut worst: f64 = 0.0;
        let scale = self.mass_inflow.abs().max(f64::MIN_POSITIVE);
        for &xi in stations {
            worst = worst.max((self.mass_at(xi)? - self.mass_inflow).abs() / scale);
        }
        Ok(worst)
    }

    /// The stations at which [`TrackSolution::run_mass_drift`] measures the mass:
    /// [`MASS_STATIONS`] of them, uniform on [0, xi_end].
    pub fn mass_stations(&self) -> Vec<f64> {
        (0..MASS_STATIONS)
            .map(|i| self.xi_end * i as f64 / (MASS_STATIONS - 1) as f64)
            .collect()
    }

    /// The largest relative change of the mass from the inflow's over the run: over
    /// [`TrackSolution::mass_stations`] (the `mass_drift` of `segflux track`).
    pub fn run_mass_drift(&self) -> Result<f64> {
        self.mass_drift(&self.mass_stations())
    }

    /// phi at the points `(xi[k], psi[k])` (on a front, the value above it, as
    /// [`TrackSolution::phi_at`]), building one profile per distinct station: a grid of
    /// m stations costs m profiles, not one per point.
    ///
    /// # Errors
    /// [`Error::BadPoint`] for a point outside [0, xi_end] x [0, 1]; [`Error::BadPoint`]
    /// too when the two slices differ in length (for the first point without a partner).
    pub fn phi_at_points(&self, xi: &[f64], psi: &[f64]) -> Result<Vec<f64>> {
        if xi.len() != psi.len() {
            let k = xi.len().min(psi.len());
            return Err(Error::BadPoint {
                xi: xi.get(k).copied().unwrap_or(f64::NAN),
                psi: psi.get(k).copied().unwrap_or(f64::NAN),
                xi_end: self.xi_end,
            });
        }
        let mut order: Vec<usize> = (0..xi.len()).collect();
        order.sort_by(|&a, &b| xi[a].total_cmp(&xi[b]));
        let mut out = vec![0.0; xi.len()];
        let mut k = 0;
        while k < order.len() {
            let x = xi[order[k]];
            let mut end = k;
            while end < order.len() && xi[order[end]].to_bits() == x.to_bits() {
                end += 1;
            }
            for &i in &order[k..end] {
                self.check_xi(x, psi[i])?;
            }
            let prof = self.profile_at(x)?;
            for &i in &order[k..end] {
                out[i] = phi_in_profile(&prof, psi[i]);
            }
            k = end;
        }
        Ok(out)
    }

    /// phi on the grid `stations` x `depths`, station-major (`depths.len()` values per
    /// station), calling `done(i)` after station `i`. A station beyond xi_end is read at
    /// xi_end (the last station of a grid over [0, xi_end] may pass it by rounding).
    ///
    /// # Errors
    /// [`Error::BadPoint`] for a negative station or a depth outside [0, 1].
    pub fn phi_on_grid(
        &self,
        stations: &[f64],
        depths: &[f64],
        mut done: impl FnMut(usize),
    ) -> Result<Vec<f64>> {
        let mut phi = Vec::with_capacity(stations.len() * depths.len());
        for (i, &xi) in stations.iter().enumerate() {
            let x = xi.min(self.xi_end);
            for &p in depths {
                self.check_xi(x, p)?;
            }
            let prof = self.profile_at(x)?;
            phi.extend(depths.iter().map(|&p| phi_in_profile(&prof, p)));
            done(i);
        }
        Ok(phi)
    }

    /// The fronts as CSV: one row per front, its geometry, states, kind, group and topology.
    pub fn fronts_csv(&self) -> String {
        let mut s = String::with_capacity(self.fronts.len() * 120);
        s += "id,xi0,psi0,xi1,psi1,speed,below,above,kind,group,group_kind,created_by,ended_by\n";
        for (i, f) in self.fronts.iter().enumerate() {
            let xi1 = f.xi1.min(self.xi_end);
            let g = self.groups[f.group as usize];
            s += &format!(
                "{i},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                f.xi0,
                f.psi0,
                xi1,
                f.psi_at(xi1),
                f.speed,
                f.below,
                f.above,
                match f.kind {
                    FrontKind::Step => "step",
                    FrontKind::Shock => "shock",
                },
                f.group,
                match g.kind {
                    GroupKind::CentredFan => "centred-fan",
                    GroupKind::NonCentredFan => "non-centred-fan",
                    GroupKind::Shock => "shock",
                },
                f.created_by,
                f.ended_by.map_or(String::new(), |e| e.to_string()),
            );
        }
        s
    }
}
