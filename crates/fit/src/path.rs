//! The smoothed objective that guides the fit's first stage: the profile data coarsened
//! into wide bins.
//!
//! Point data and narrow bins make the least-squares objective rugged: each time a shock
//! crosses a datum the cost changes steeply over a tiny parameter range, and a local
//! descent stops at the first such step. Comparing the model over wider windows smooths
//! the steps, but comparing a *wider model window* with the *same datum* is biased: on the
//! thin layers of the pinched structure (psi_A = 0.03) it prefers a wrong structure
//! (chi2 = 506 at a wrong minimum against 538 at the truth for +-0.05 windows). Here both
//! sides are coarsened alike: the data of one station, in depth order, are merged into
//! groups spanning at least [`PATH_SPANS`] of the depth; each group is one datum, the
//! width-weighted mean of its members over their cells (a bin's cell is the bin, a point's
//! the stretch of depth nearer to it than to the station's other points), compared with
//! the model's average over the group's whole span, with the standard deviation of that
//! mean. For bins that tile the depth the coarse datum is exactly the average of the
//! truth over its span plus noise, so the truth stays the minimum of the coarse objective;
//! for points it is a midpoint rule, accurate away from shocks. The coarse objective only
//! chooses where the descents on the data's own objective start: it never judges.

use crate::data::{Data, Measurement, Profiles, Sample};

/// The levels of the first stage, coarsest first: bins spanning at least a fifth of the
/// depth (a profile keeps five values, enough to place its two or three waves, while a
/// shock crossing one coarse bin changes its average continuously over a parameter range
/// several times wider than the data's own bins of 1/20), then every datum alone over its
/// cell (a point as the average over the stretch of depth nearest to it: continuous in
/// the parameters, and close to the data's own objective, so that its minimum lies in
/// the basin of the data's minimum, which for point data on thin layers is narrow). The
/// first stage descends through the levels in turn, each from the last one's minimum.
pub const PATH_SPANS: [f64; 2] = [0.2, 0.0];
/// A group is complete when its span is within this of the asked span: depths written
/// with a few digits differ from their decimal values by ~1e-17, and a difference such as
/// 0.6 - 0.4 comes out 4e-17 short, which must not merge one more datum into the group.
const SPAN_ROUNDING: f64 = 1e-12;

/// The coarsened data: the groups as bins (in the data's depth coordinate), their values
/// and standard deviations.
#[derive(Debug, Clone)]
pub struct Coarse {
    /// The groups as bin measurements.
    pub data: Data,
    /// The group values.
    pub obs: Vec<f64>,
    /// Their standard deviations.
    pub sigma: Vec<f64>,
}

/// The data of `profiles` (with standard deviations `sigma`, one per row) coarsened into
/// groups spanning at least `span` of the depth at each station; `None` when that changes
/// nothing (every datum is a bin that already spans `span`).
pub fn coarsen(profiles: &Profiles, sigma: &[f64], span: f64) -> Option<Coarse> {
    // Stations in order of first appearance, rows of each sorted by depth.
    let mut stations: Vec<(u64, Vec<usize>)> = Vec::new();
    for (i, r) in profiles.rows.iter().enumerate() {
        let key = r.xi.to_bits();
        match stations.iter_mut().find(|s| s.0 == key) {
            Some(s) => s.1.push(i),
            None => stations.push((key, vec![i])),
        }
    }
    let centre = |r: &Measurement| match r.sample {
        Sample::Point(c) => c,
        Sample::Bin { lo, hi } => 0.5 * (lo + hi),
    };
    let mut rows = Vec::new();
    let mut obs = Vec::new();
    let mut sig = Vec::new();
    let mut merged = false;
    for (_, mut idx) in stations {
        idx.sort_by(|&a, &b| centre(&profiles.rows[a]).total_cmp(&centre(&profiles.rows[b])));
        // The cell of each datum: its bin, or for a point the stretch nearer to it than to
        // the neighbouring points of the station.
        let points: Vec<f64> = idx
            .iter()
            .filter_map(|&i| match profiles.rows[i].sample {
                Sample::Point(c) => Some(c),
                Sample::Bin { .. } => None,
            })
            .collect();
        let cell = |r: &Measurement| -> (f64, f64) {
            match r.sample {
                Sample::Bin { lo, hi } => (lo, hi),
                Sample::Point(c) => {
                    let k = points.partition_point(|&p| p < c);
                    let below = points[..k].last().map_or(0.0, |&p| 0.5 * (p + c));
                    let j = points.partition_point(|&p| p <= c);
                    let above = points.get(j).map_or(1.0, |&p| 0.5 * (p + c));
                    (below, above)
                }
            }
        };
        // Groups of consecutive data spanning at least `span`; a short last group joins
        // the one before.
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut current: Vec<usize> = Vec::new();
        let mut start = f64::INFINITY;
        for &i in &idx {
            let (a, b) = cell(&profiles.rows[i]);
            start = start.min(a);
            current.push(i);
            if b - start >= span - SPAN_ROUNDING {
                groups.push(std::mem::take(&mut current));
                start = f64::INFINITY;
            }
        }
        if !current.is_empty() {
            match groups.last_mut() {
                Some(last) => last.extend(current),
                None => groups.push(current),
            }
        }
        for g in groups {
            // A point datum becomes the average over its cell: a change even alone.
            merged |= g.len() > 1
                || g.iter()
                    .any(|&i| matches!(profiles.rows[i].sample, Sample::Point(_)));
            let cells: Vec<(f64, f64)> = g.iter().map(|&i| cell(&profiles.rows[i])).collect();
            let lo = cells.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
            let hi = cells.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max);
            let widths: Vec<f64> = cells.iter().map(|c| (c.1 - c.0).max(0.0)).collect();
            let total: f64 = widths.iter().sum();
            // Equal weights where the cells have no width (points at one depth).
            let w: Vec<f64> = if total > 0.0 {
                widths.iter().map(|x| x / total).collect()
            } else {
                vec![1.0 / g.len() as f64; g.len()]
            };
            let value: f64 = g
                .iter()
                .zip(&w)
                .map(|(&i, w)| w * profiles.rows[i].phi)
                .sum();
            let s: f64 = g
                .iter()
                .zip(&w)
                .map(|(&i, w)| (w * sigma[i]).powi(2))
                .sum::<f64>()
                .sqrt();
            if hi <= lo || s <= 0.0 || !s.is_finite() {
                return None;
            }
            let first = &profiles.rows[g[0]];
            rows.push(Measurement {
                xi: first.xi,
                sample: Sample::Bin { lo, hi },
                phi: value,
                sigma: Some(s),
                line: first.line,
            });
            obs.push(value);
            sig.push(s);
        }
    }
    merged.then(|| Coarse {
        data: Data::Profiles(Profiles {
            file: profiles.file.clone(),
            physical: profiles.physical,
            rows,
        }),
        obs,
        sigma: sig,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn profiles(rows: &[(f64, Sample, f64)]) -> Profiles {
        Profiles {
            file: "t".into(),
            physical: false,
            rows: rows
                .iter()
                .map(|&(xi, sample, phi)| Measurement {
                    xi,
                    sample,
                    phi,
                    sigma: Some(0.02),
                    line: 0,
                })
                .collect(),
        }
    }

    /// Twenty bins of 1/20 at one station become five groups of four, each the mean of its
    /// bins with sigma / 2; a short last group joins the one before.
    #[test]
    fn bins_merge_into_spans() {
        let rows: Vec<(f64, Sample, f64)> = (0..20)
            .map(|i| {
                let (lo, hi) = (i as f64 / 20.0, (i + 1) as f64 / 20.0);
                (0.5, Sample::Bin { lo, hi }, i as f64 / 19.0)
            })
            .collect();
        let p = profiles(&rows);
        let c = coarsen(&p, &[0.02; 20], PATH_SPANS[0]).unwrap();
        assert_eq!(c.obs.len(), 5);
        let short = profiles(&rows[..18]);
        let d = coarsen(&short, &[0.02; 18], PATH_SPANS[0]).unwrap();
        assert_eq!(
            d.obs.len(),
            4,
            "the two bins of [0.8, 0.9] join the group before"
        );
        let Data::Profiles(q) = &c.data else {
            unreachable!()
        };
        assert_eq!(q.rows[0].sample, Sample::Bin { lo: 0.0, hi: 0.2 });
        let mean: f64 = (0..4).map(|i| i as f64 / 19.0).sum::<f64>() / 4.0;
        assert!((c.obs[0] - mean).abs() < 1e-15);
        assert!((c.sigma[0] - 0.02 / 2.0).abs() < 1e-15);
        // Means of equal bins tile the mass.
        let total: f64 = c
            .obs
            .iter()
            .zip(&q.rows)
            .map(|(v, r)| match r.sample {
                Sample::Bin { lo, hi } => v * (hi - lo),
                Sample::Point(_) => unreachable!(),
            })
            .sum();
        let want: f64 = (0..20).map(|i| i as f64 / 19.0 / 20.0).sum();
        assert!((total - want).abs() < 1e-14);
    }

    /// Points get the cells between their neighbours; stations stay apart; a station
    /// whose data already span the whole depth merges nothing.
    #[test]
    fn points_get_cells() {
        let rows = [
            (0.5, Sample::Point(0.1), 0.0),
            (0.5, Sample::Point(0.3), 1.0),
            (1.0, Sample::Point(0.5), 0.5),
        ];
        let c = coarsen(&profiles(&rows), &[0.02; 3], PATH_SPANS[0]).unwrap();
        let Data::Profiles(q) = &c.data else {
            unreachable!()
        };
        // 0.1 owns [0, 0.2], which spans 0.2: a group; 0.3 owns [0.2, 1].
        assert_eq!(q.rows.len(), 3);
        assert_eq!(q.rows[0].sample, Sample::Bin { lo: 0.0, hi: 0.2 });
        assert_eq!(q.rows[1].sample, Sample::Bin { lo: 0.2, hi: 1.0 });
        assert_eq!(q.rows[2].sample, Sample::Bin { lo: 0.0, hi: 1.0 });
        let wide = [
            (0.5, Sample::Bin { lo: 0.0, hi: 0.5 }, 0.1),
            (0.5, Sample::Bin { lo: 0.5, hi: 1.0 }, 0.2),
        ];
        assert!(coarsen(&profiles(&wide), &[0.02; 2], PATH_SPANS[0]).is_none());
    }
}
