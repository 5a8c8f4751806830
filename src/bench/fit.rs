//! The fits and curve comparisons the benchmark charts and the validation cases use. Each is
//! tested below on synthetic input with a known answer.

use std::path::Path;

/// Relative L2 error sqrt(sum (a - b)^2 / sum b^2) of values `a` against references `b`.
pub fn relative_l2(pairs: &[(f64, f64)]) -> f64 {
    let num: f64 = pairs.iter().map(|(a, b)| (a - b).powi(2)).sum();
    let den: f64 = pairs.iter().map(|(_, b)| b * b).sum();
    (num / den.max(f64::MIN_POSITIVE)).sqrt()
}

/// Linear interpolation in a table sorted by x; None outside it.
pub fn interpolate(table: &[(f64, f64)], x: f64) -> Option<f64> {
    let k = table.iter().position(|p| p.0 >= x)?;
    if k == 0 {
        return (table[0].0 == x).then_some(table[0].1);
    }
    let (p0, p1) = (table[k - 1], table[k]);
    Some(p0.1 + (p1.1 - p0.1) * (x - p0.0) / (p1.0 - p0.0))
}

/// Least-squares slope of y over x.
pub fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// The exponent b and factor a of y = a x^b, fitted in log-log by least squares.
pub fn power_law(points: &[(f64, f64)]) -> (f64, f64) {
    let logs: Vec<(f64, f64)> = points.iter().map(|p| (p.0.ln(), p.1.ln())).collect();
    let b = slope(&logs);
    let n = logs.len() as f64;
    let ln_a =
        (logs.iter().map(|p| p.1).sum::<f64>() - b * logs.iter().map(|p| p.0).sum::<f64>()) / n;
    (b, ln_a.exp())
}

/// Indices of the Pareto front of (cost, error) points, both to be small, by cost.
pub fn pareto(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        points[a]
            .0
            .total_cmp(&points[b].0)
            .then(points[a].1.total_cmp(&points[b].1))
    });
    let mut best = f64::INFINITY;
    order
        .into_iter()
        .filter(|&k| {
            let keep = points[k].1 < best;
            best = best.min(points[k].1);
            keep
        })
        .collect()
}

/// A reference table from a CSV file: a header line, then `x,y` rows (`#` starts a comment).
pub fn read_table(path: &Path) -> Result<Vec<(f64, f64)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read: {e}"))?;
    let mut rows = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("line {}: {e}", k + 1))?;
        if v.len() != 2 {
            return Err(format!("line {}: {} columns, expected 2", k + 1, v.len()));
        }
        rows.push((v[0], v[1]));
    }
    Ok(rows)
}

/// How a simulated curve z(t) departs from a reference table over a window of t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveError {
    /// Root mean square of the relative error at the table's points in the window.
    pub rms_relative: f64,
    /// The largest relative error there (signed: positive runs ahead).
    pub worst_relative: f64,
    /// Least-squares slope dz/dt of the simulation over the window, over the table's.
    pub slope_ratio: f64,
    /// Table points in the window outside the simulated curve's range (not compared).
    pub missing: usize,
}

/// The simulated curve against the reference at the reference's points within `window`.
pub fn curve_error(
    ours: &[(f64, f64)],
    reference: &[(f64, f64)],
    window: (f64, f64),
) -> CurveError {
    let inside = |p: &&(f64, f64)| p.0 >= window.0 && p.0 <= window.1;
    let rel: Vec<f64> = reference
        .iter()
        .filter(inside)
        .filter_map(|&(t, z)| interpolate(ours, t).map(|zs| zs / z - 1.0))
        .collect();
    let missing = reference.iter().filter(inside).count() - rel.len();
    let rms_relative = (rel.iter().map(|e| e * e).sum::<f64>() / rel.len().max(1) as f64).sqrt();
    let worst_relative = rel
        .iter()
        .copied()
        .fold(0.0f64, |w, e| if e.abs() > w.abs() { e } else { w });
    let ours_in: Vec<(f64, f64)> = ours.iter().filter(inside).copied().collect();
    let theirs_in: Vec<(f64, f64)> = reference.iter().filter(inside).copied().collect();
    CurveError {
        rms_relative,
        worst_relative,
        slope_ratio: slope(&ours_in) / slope(&theirs_in),
        missing,
    }
}

/// The start delay d in [0, max_delay] that brings the simulated curve closest to the table
/// (least RMS relative error within `window`, comparing ours(t - d) with the table at t), and
/// the error left at that delay. An experiment that releases its fluid by opening a gate starts
/// later than a simulation released at t = 0; the delay is that gate time, fitted once. A delay
/// that leaves fewer table points uncovered wins first: one must not win by comparing fewer.
pub fn fitted_delay(
    ours: &[(f64, f64)],
    reference: &[(f64, f64)],
    window: (f64, f64),
    max_delay: f64,
) -> (f64, CurveError) {
    const STEP: f64 = 1e-3;
    let steps = (max_delay / STEP + 1e-9).floor().max(0.0) as usize;
    (0..=steps)
        .map(|k| {
            let d = k as f64 * STEP;
            let delayed: Vec<(f64, f64)> = ours.iter().map(|&(t, z)| (t + d, z)).collect();
            (d, curve_error(&delayed, reference, window))
        })
        .min_by(|a, b| {
            (a.1.missing, a.1.rms_relative)
                .partial_cmp(&(b.1.missing, b.1.rms_relative))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .expect("at least the delay 0 is tried")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_l2_of_a_one_percent_offset() {
        let pairs: Vec<(f64, f64)> = (1..50).map(|k| (1.01 * k as f64, k as f64)).collect();
        assert!((relative_l2(&pairs) - 0.01).abs() < 1e-12);
        let alternating: Vec<(f64, f64)> = (0..10)
            .map(|k| (if k % 2 == 0 { 2.1 } else { 1.9 }, 2.0))
            .collect();
        assert!((relative_l2(&alternating) - 0.05).abs() < 1e-12);
    }

    #[test]
    fn curve_error_of_a_curve_five_percent_ahead() {
        let reference: Vec<(f64, f64)> = (0..15)
            .map(|k| (0.2 * k as f64, 1.0 + 0.8 * k as f64))
            .collect();
        // sampled finer than the table, 5 % ahead everywhere
        let ours: Vec<(f64, f64)> = (0..300)
            .map(|k| {
                let t = 0.01 * k as f64;
                (t, 1.05 * (1.0 + 4.0 * t))
            })
            .collect();
        let e = curve_error(&ours, &reference, (0.9, 2.9));
        assert!((e.rms_relative - 0.05).abs() < 1e-9, "{e:?}");
        assert!((e.worst_relative - 0.05).abs() < 1e-9, "{e:?}");
        assert!((e.slope_ratio - 1.05).abs() < 1e-9, "{e:?}");
        // a curve that lags by 10 % at one point only
        let mut lagging = reference.clone();
        lagging[10].1 *= 0.9;
        let e = curve_error(&lagging, &reference, (0.9, 2.9));
        assert!((e.worst_relative + 0.1).abs() < 1e-9, "{e:?}");
        assert!((e.rms_relative - 0.1 / 10f64.sqrt()).abs() < 1e-9, "{e:?}");
    }

    #[test]
    fn fitted_delay_recovers_a_known_delay() {
        // a table z = 1 + t^2 and a run 0.2 ahead of it in time, sampled finer than the table
        let reference: Vec<(f64, f64)> = (0..15)
            .map(|k| 0.2 * k as f64)
            .map(|t| (t, 1.0 + t * t))
            .collect();
        let ours: Vec<(f64, f64)> = (0..4000)
            .map(|k| 1e-3 * k as f64)
            .map(|t| (t, 1.0 + (t + 0.2) * (t + 0.2)))
            .collect();
        let (d, e) = fitted_delay(&ours, &reference, (0.9, 2.9), 0.5);
        assert!((d - 0.2).abs() < 1e-9 && e.missing == 0, "delay {d}");
        // a run that starts at t = 0.85, 50 % off before t = 0.95: delays over 0.15 leave the
        // table point at 1.0 uncovered and would fit the rest exactly; they must not win
        let late: Vec<(f64, f64)> = ours
            .iter()
            .filter(|p| p.0 >= 0.85)
            .map(|&(t, z)| (t, if t < 0.95 { 1.5 * z } else { z }))
            .collect();
        let (dl, el) = fitted_delay(&late, &reference, (0.9, 2.9), 0.5);
        assert!(el.missing == 0 && dl <= 0.15 + 1e-9, "delay {dl}, {el:?}");
        assert_eq!(curve_error(&late, &reference, (0.9, 2.9)).missing, 0);
        let shifted: Vec<(f64, f64)> = late.iter().map(|&(t, z)| (t + 0.2, z)).collect();
        assert_eq!(curve_error(&shifted, &reference, (0.9, 2.9)).missing, 1);
        assert!(
            e.rms_relative < 1e-6 && e.worst_relative.abs() < 1e-6,
            "{e:?}"
        );
        // without the delay it is ahead everywhere; a bound below the delay stops at the bound
        assert!(curve_error(&ours, &reference, (0.9, 2.9)).worst_relative > 0.1);
        let (d, e) = fitted_delay(&ours, &reference, (0.9, 2.9), 0.1);
        assert!(
            (d - 0.1).abs() < 1e-9 && e.worst_relative > 0.03,
            "{d} {e:?}"
        );
    }
    #[test]
    fn power_law_fit_recovers_the_exponent() {
        let pts: Vec<(f64, f64)> = [1e3, 1e4, 3e4, 1e5]
            .iter()
            .map(|&n: &f64| (n, 3.0 * n.powf(1.2)))
            .collect();
        let (b, a) = power_law(&pts);
        assert!((b - 1.2).abs() < 1e-9 && (a - 3.0).abs() < 1e-6, "{b} {a}");
    }

    #[test]
    fn pareto_front_keeps_the_undominated_points() {
        let pts = [
            (1.0, 0.5),
            (2.0, 0.6),
            (2.0, 0.3),
            (4.0, 0.1),
            (5.0, 0.2),
            (0.5, 0.9),
        ];
        assert_eq!(pareto(&pts), vec![5, 0, 2, 3]);
    }

    #[test]
    fn table_interpolation_and_reading() {
        let t = [(0.0, 1.0), (1.0, 3.0)];
        assert_eq!(interpolate(&t, 0.25), Some(1.5));
        assert_eq!(interpolate(&t, 0.0), Some(1.0));
        assert_eq!(interpolate(&t, 1.5), None);
        let dir = std::env::temp_dir().join(format!("smelt-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("t.csv");
        std::fs::write(&f, "T,Z\n0,1 # start\n0.5, 2\n").unwrap();
        assert_eq!(read_table(&f).unwrap(), vec![(0.0, 1.0), (0.5, 2.0)]);
        std::fs::write(&f, "T,Z\n0,1,2\n").unwrap();
        assert!(read_table(&f).unwrap_err().contains("line 2: 3 columns"));
    }
}
