//! Synthetic data for tests, examples and benchmarks: the forward model at known
//! parameters, plus seeded Gaussian noise.

use std::collections::BTreeMap;

use crate::data::{Data, Measurement, Profiles, Sample};
use crate::error::Result;
use crate::model::Problem;

/// A small deterministic generator (SplitMix64) with Gaussian draws (Box-Muller), so that
/// tests are reproducible without a random-number dependency.
#[derive(Debug, Clone)]
pub struct Noise {
    state: u64,
}

impl Noise {
    /// A generator with this seed.
    pub fn new(seed: u64) -> Self {
        Noise {
            state: seed ^ 0x9E37_79B9_7F4A_7C15,
        }
    }
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

/// The layout of a synthetic profile data set: `bins` equal bins over the depth at each
/// station (or `bins` point values at the bin centres when `points`).
#[derive(Debug, Clone)]
pub struct Layout {
    /// The stations xi.
    pub stations: Vec<f64>,
    /// Measurements per station.
    pub bins: usize,
    /// Point values at the bin centres instead of bin averages.
    pub points: bool,
    /// The standard deviation of each measurement.
    pub sigma: f64,
}

impl Layout {
    /// The measurement positions, with phi = 0 (to be filled by the model).
    pub fn skeleton(&self) -> Data {
        let mut rows = Vec::new();
        for &xi in &self.stations {
            for i in 0..self.bins {
                let (lo, hi) = (
                    i as f64 / self.bins as f64,
                    (i + 1) as f64 / self.bins as f64,
                );
                rows.push(Measurement {
                    xi,
                    sample: if self.points {
                        Sample::Point(0.5 * (lo + hi))
                    } else {
                        Sample::Bin { lo, hi }
                    },
                    phi: 0.0,
                    sigma: Some(self.sigma),
                    line: 0,
                });
            }
        }
        Data::Profiles(Profiles {
            file: "synthetic".into(),
            physical: false,
            rows,
        })
    }
}

/// Data from `problem` at `values` on `layout`, with noise of standard deviation
/// `layout.sigma` times `noise_factor` (0 for exact data) from `seed`.
pub fn synthetic(
    problem: &Problem,
    values: &BTreeMap<String, f64>,
    layout: &Layout,
    noise_factor: f64,
    seed: u64,
) -> Result<Data> {
    let mut data = layout.skeleton();
    let model = problem.predict(values, &data)?.values;
    let mut rng = Noise::new(seed);
    if let Data::Profiles(p) = &mut data {
        for (r, m) in p.rows.iter_mut().zip(model) {
            r.phi = m + noise_factor * layout.sigma * rng.normal();
        }
    }
    Ok(data)
}

/// A value map from pairs.
pub fn values(pairs: &[(&str, f64)]) -> BTreeMap<String, f64> {
    pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}
