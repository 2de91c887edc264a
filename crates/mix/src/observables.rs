//! Observables of a march: the final layers the theory predicts, the distance at which each
//! species' final layer becomes pure, the layer order the march ends with, and the mass of
//! each species along xi.
//!
//! **Final layers.** With every pair of the species present at the inflow segregating
//! (rate > 0), the state of zero flux that the march tends to is the stack of pure layers in size
//! order, smallest at the base: an interface between two pure phases is a stationary
//! shock, stable (admissible) only with the larger species above. Each layer's thickness
//! in psi is the species' inflow mass (the depth integral is conserved), so from the base
//! the layers are [0, m_0], [m_0, m_0 + m_1], ... (the inflow mass fractions, in reverse
//! size order from the surface). A pair of present species with rate 0 does not separate:
//! the prediction is then marked undetermined.
//!
//! **Purity distance.** Species k's deviation from its final layer at station xi is
//! d_k(xi) = integral over psi of |phi_k - 1_{layer k}|. Its final layer is pure from the
//! first station after which d_k stays at most [`PURITY_CELLS`] times the largest cell width
//! (a layer whose edges are resolved to one cell each, wherever they fall in their cells).
//! In the exact solution d_k falls to zero where the last wave carrying species k into or
//! out of its layer merges with the layer's edge; the march's distance converges to that as
//! the cells shrink (the threshold is O(h)).

use serde::{Deserialize, Serialize};

use crate::mixture::Mixture;

/// Largest deviation from the final layer, in cell widths, that counts as pure: one cell
/// for each of the layer's (at most two) edges is the resolution limit of a grid, and a
/// sharp edge that falls inside a cell leaves that cell mixed by up to its width.
pub const PURITY_CELLS: f64 = 2.0;

/// One layer of the predicted final state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinalLayer {
    /// Species index.
    pub species: usize,
    /// Bottom of the layer in psi.
    pub bottom: f64,
    /// Top of the layer in psi.
    pub top: f64,
}

/// The predicted final layers of `mix` for inflow masses `masses` (from the base up), and
/// whether the prediction is determined (every pair of species with mass > 0 has rate > 0).
pub fn final_layers(mix: &Mixture, masses: &[f64]) -> (Vec<FinalLayer>, bool) {
    let n = mix.len();
    let last = masses.iter().rposition(|&m| m > 0.0).unwrap_or(n - 1);
    let mut below = 0.0;
    let mut layers = Vec::with_capacity(n);
    for (k, &m) in masses.iter().enumerate() {
        // The last layer ends at the surface exactly (the masses sum to 1 to rounding).
        let top = if k >= last { 1.0 } else { (below + m).min(1.0) };
        layers.push(FinalLayer {
            species: k,
            bottom: below,
            top,
        });
        below = top;
    }
    let present: Vec<usize> = (0..n).filter(|&k| masses[k] > 0.0).collect();
    let determined = present.iter().enumerate().all(|(a, &i)| {
        present[a + 1..].iter().all(|&j| {
            mix.pairs()
                .iter()
                .any(|p| (p.large == j && p.small == i) || (p.large == i && p.small == j))
        })
    });
    (layers, determined)
}

/// Tracks d_k(xi) of the module docs along a march.
#[derive(Debug, Clone)]
pub struct PurityTracker {
    layers: Vec<FinalLayer>,
    /// Per cell and layer: the fraction of the cell inside the layer (cell-major).
    inside: Vec<f64>,
    widths: Vec<f64>,
    threshold: f64,
    /// Last station at which d_k exceeded the threshold (None: never).
    last_impure: Vec<Option<f64>>,
    /// d_k at the last update.
    deviation: Vec<f64>,
}

impl PurityTracker {
    /// For `layers` on cells with the given psi edges.
    pub fn new(layers: Vec<FinalLayer>, edges: &[f64]) -> Self {
        let n = layers.len();
        let cells = edges.len() - 1;
        let widths: Vec<f64> = edges.windows(2).map(|w| w[1] - w[0]).collect();
        let mut inside = vec![0.0; cells * n];
        for i in 0..cells {
            for (k, l) in layers.iter().enumerate() {
                let overlap = edges[i + 1].min(l.top) - edges[i].max(l.bottom);
                inside[i * n + k] = (overlap.max(0.0) / widths[i]).min(1.0);
            }
        }
        let wmax = widths.iter().copied().fold(0.0, f64::max);
        PurityTracker {
            layers,
            inside,
            widths,
            threshold: PURITY_CELLS * wmax,
            last_impure: vec![None; n],
            deviation: vec![f64::INFINITY; n],
        }
    }

    /// Record the state `phi` (cell-major) at station `xi`.
    pub fn update(&mut self, xi: f64, phi: &[f64]) {
        let n = self.layers.len();
        self.deviation.iter_mut().for_each(|d| *d = 0.0);
        for (i, w) in self.widths.iter().enumerate() {
            for k in 0..n {
                self.deviation[k] += w * (phi[i * n + k] - self.inside[i * n + k]).abs();
            }
        }
        for k in 0..n {
            if self.deviation[k] > self.threshold {
                self.last_impure[k] = Some(xi);
            }
        }
    }

    /// The purity distance of each species (the last impure station, 0 if it never was;
    /// `None` if it is impure at the last update).
    pub fn distances(&self) -> Vec<Option<f64>> {
        (0..self.layers.len())
            .map(|k| {
                if self.deviation[k] > self.threshold {
                    None
                } else {
                    Some(self.last_impure[k].unwrap_or(0.0))
                }
            })
            .collect()
    }

    /// d_k at the last update.
    pub fn deviations(&self) -> &[f64] {
        &self.deviation
    }

    /// The threshold below which a layer counts as pure.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }
}

/// What the march says about the final state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Observables {
    /// The predicted final layers, from the base up.
    pub layers: Vec<FinalLayer>,
    /// Whether the prediction is determined (see [`final_layers`]).
    pub determined: bool,
    /// Per species: the station from which its final layer is pure (`None`: not by the end
    /// of the march).
    pub purity_distance: Vec<Option<f64>>,
    /// Per species: the deviation d_k at the end of the march.
    pub deviation: Vec<f64>,
    /// The deviation counted as pure ([`PURITY_CELLS`] cell widths).
    pub purity_threshold: f64,
    /// Species ordered by their centre of mass in psi at the end of the march, from the base
    /// up (species of zero mass left out).
    pub order: Vec<usize>,
    /// Per species: its centre of mass in psi at the end (`None` for zero mass).
    pub centre_of_mass: Vec<Option<f64>>,
}

/// The centre of mass of each species of `phi` (cell-major) on cells of the given psi edges.
pub fn centres_of_mass(phi: &[f64], edges: &[f64], n: usize) -> Vec<Option<f64>> {
    let mut m = vec![0.0; n];
    let mut mom = vec![0.0; n];
    for i in 0..edges.len() - 1 {
        let w = edges[i + 1] - edges[i];
        let c = 0.5 * (edges[i] + edges[i + 1]);
        for k in 0..n {
            m[k] += w * phi[i * n + k];
            mom[k] += w * c * phi[i * n + k];
        }
    }
    m.iter()
        .zip(&mom)
        .map(|(&m, &q)| (m > 0.0).then(|| q / m))
        .collect()
}
