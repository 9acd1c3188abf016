//! Statistics on curves: a curve is a list of `(t, y)` points sorted by `t`.

/// A curve: `(t, y)` points sorted by increasing `t`.
pub type Curve = [(f64, f64)];

/// Zips two equally long columns into a curve.
pub fn zip(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    t.iter().copied().zip(y.iter().copied()).collect()
}

/// The curve's value at `t` by linear interpolation; `None` outside its time range (or for
/// an empty curve). At a repeated time the first matching segment is used.
pub fn interp(curve: &Curve, t: f64) -> Option<f64> {
    let (first, last) = (curve.first()?, curve.last()?);
    if !(t >= first.0 && t <= last.0) {
        return None;
    }
    // First point with time >= t.
    let k = curve.partition_point(|p| p.0 < t);
    let b = curve[k];
    if k == 0 || b.0 == t {
        return Some(b.1);
    }
    let a = curve[k - 1];
    let f = (t - a.0) / (b.0 - a.0);
    Some(a.1 + f * (b.1 - a.1))
}

/// The curve at each of `ts` (see [`interp`]).
pub fn interp_at(curve: &Curve, ts: &[f64]) -> Vec<Option<f64>> {
    ts.iter().map(|&t| interp(curve, t)).collect()
}

/// Mean absolute error of `curve` against `reference`: the mean of |y − ref(t)| over the
/// points of `curve` whose time lies in the reference's time range and in `[t0, t1]`,
/// `ref(t)` interpolated linearly. Returns the error and the number of points used, `None`
/// when no point is in range.
pub fn mae_window(curve: &Curve, reference: &Curve, t0: f64, t1: f64) -> Option<(f64, usize)> {
    let (mut sum, mut n) = (0.0, 0usize);
    for &(t, y) in curve {
        if t < t0 || t > t1 {
            continue;
        }
        if let Some(r) = interp(reference, t) {
            sum += (y - r).abs();
            n += 1;
        }
    }
    (n > 0).then(|| (sum / n as f64, n))
}

/// Mean absolute error of `curve` against `reference` over their common time range (see
/// [`mae_window`]).
pub fn mae(curve: &Curve, reference: &Curve) -> Option<(f64, usize)> {
    mae_window(curve, reference, f64::NEG_INFINITY, f64::INFINITY)
}

/// The point of largest `y` (the first one of equal maxima); NaNs are skipped.
pub fn argmax(curve: &Curve) -> Option<(f64, f64)> {
    curve
        .iter()
        .copied()
        .filter(|p| !p.1.is_nan())
        .fold(None, |best, p| match best {
            Some(b) if b.1 >= p.1 => Some(b),
            _ => Some(p),
        })
}

/// The point of smallest `y` (the first one of equal minima); NaNs are skipped.
pub fn argmin(curve: &Curve) -> Option<(f64, f64)> {
    let neg: Vec<(f64, f64)> = curve.iter().map(|&(t, y)| (t, -y)).collect();
    argmax(&neg).map(|(t, y)| (t, -y))
}

/// The points of `curve` with `t0 ≤ t ≤ t1`.
pub fn window(curve: &Curve, t0: f64, t1: f64) -> Vec<(f64, f64)> {
    curve
        .iter()
        .copied()
        .filter(|p| p.0 >= t0 && p.0 <= t1)
        .collect()
}

/// How well `curve` follows measured `points`: `curve` interpolated linearly at each point's
/// time in `[t0, t1]` (points outside the curve's time range are left out).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Agreement {
    /// Root-mean-square error, √(mean (y − y_ref)²).
    pub rmse: f64,
    /// Pearson's correlation coefficient of y and y_ref (NaN when either is constant).
    pub correlation: f64,
    /// Bias, mean (y − y_ref).
    pub bias: f64,
    /// Centred RMS difference, √(mean ((y − ȳ) − (y_ref − ȳ_ref))²) = √(rmse² − bias²): the
    /// error left when each series is taken about its own mean (Taylor 2001).
    pub centred_rmse: f64,
    /// Number of points compared.
    pub count: usize,
}

/// The [`Agreement`] of `curve` with `points` (in any time order) over `[t0, t1]`; `None`
/// when no point is in range.
pub fn agreement(curve: &Curve, points: &[(f64, f64)], t0: f64, t1: f64) -> Option<Agreement> {
    let pairs: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.0 >= t0 && p.0 <= t1)
        .filter_map(|&(t, r)| interp(curve, t).map(|y| (y, r)))
        .collect();
    if pairs.is_empty() {
        return None;
    }
    let n = pairs.len() as f64;
    let rmse = (pairs.iter().map(|(y, r)| (y - r).powi(2)).sum::<f64>() / n).sqrt();
    let (my, mr) = (
        pairs.iter().map(|p| p.0).sum::<f64>() / n,
        pairs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let (mut syy, mut srr, mut syr) = (0.0, 0.0, 0.0);
    for (y, r) in &pairs {
        syy += (y - my).powi(2);
        srr += (r - mr).powi(2);
        syr += (y - my) * (r - mr);
    }
    let centred = ((syy + srr - 2.0 * syr) / n).max(0.0).sqrt();
    Some(Agreement {
        rmse,
        correlation: syr / (syy * srr).sqrt(),
        bias: my - mr,
        centred_rmse: centred,
        count: pairs.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const C: [(f64, f64); 3] = [(0.0, 0.0), (1.0, 2.0), (3.0, 0.0)];

    #[test]
    fn interpolation_inside_and_outside() {
        assert_eq!(interp(&C, 0.0), Some(0.0));
        assert_eq!(interp(&C, 0.5), Some(1.0));
        assert_eq!(interp(&C, 1.0), Some(2.0));
        assert_eq!(interp(&C, 2.0), Some(1.0));
        assert_eq!(interp(&C, 3.0), Some(0.0));
        assert_eq!(interp(&C, -0.1), None);
        assert_eq!(interp(&C, 3.1), None);
        assert_eq!(interp(&C, f64::NAN), None);
        assert_eq!(interp(&[], 0.0), None);
        assert_eq!(interp(&[(1.0, 5.0)], 1.0), Some(5.0));
        assert_eq!(interp_at(&C, &[0.5, 9.0]), [Some(1.0), None]);
    }

    #[test]
    fn mae_over_the_common_range() {
        // The same curve: zero error.
        assert_eq!(mae(&C, &C), Some((0.0, 3)));
        // Shifted by 0.5 everywhere.
        let shifted: Vec<_> = C.iter().map(|&(t, y)| (t, y + 0.5)).collect();
        assert_eq!(mae(&shifted, &C), Some((0.5, 3)));
        // Points outside the reference's range are left out.
        let longer = [(0.5, 1.0), (2.0, 2.0), (4.0, 100.0)];
        assert_eq!(mae(&longer, &C), Some((0.5, 2)));
        assert_eq!(mae_window(&longer, &C, 1.0, 3.0), Some((1.0, 1)));
        assert_eq!(mae(&[(5.0, 1.0)], &C), None);
    }

    #[test]
    fn agreement_of_a_curve_with_points() {
        // y = t on [0, 4]; points y_ref = 2 t + 1 at t = 1, 2, 3 and one outside.
        let line = [(0.0, 0.0), (4.0, 4.0)];
        let pts = [(3.0, 7.0), (1.0, 3.0), (2.0, 5.0), (9.0, 0.0)];
        let a = agreement(&line, &pts, 0.0, 10.0).unwrap();
        assert_eq!(a.count, 3);
        // Errors −2, −3, −4: rms √(29/3); perfectly correlated.
        assert!((a.rmse - (29.0f64 / 3.0).sqrt()).abs() < 1e-12, "{a:?}");
        assert!((a.correlation - 1.0).abs() < 1e-12);
        // Bias −3; about their means the errors are +1, 0, −1.
        assert!((a.bias + 3.0).abs() < 1e-12);
        assert!(
            (a.centred_rmse - (2.0f64 / 3.0).sqrt()).abs() < 1e-12,
            "{a:?}"
        );
        assert!((a.centred_rmse.powi(2) + a.bias.powi(2) - a.rmse.powi(2)).abs() < 1e-12);
        let down: Vec<_> = pts.iter().map(|&(t, r)| (t, -r)).collect();
        assert!((agreement(&line, &down, 0.0, 10.0).unwrap().correlation + 1.0).abs() < 1e-12);
        assert_eq!(agreement(&line, &pts, 1.5, 2.5).unwrap().count, 1);
        assert_eq!(agreement(&line, &pts, 5.0, 8.0), None);
    }

    #[test]
    fn extremes_with_their_time() {
        assert_eq!(argmax(&C), Some((1.0, 2.0)));
        assert_eq!(argmin(&C), Some((0.0, 0.0)));
        let with_nan = [(0.0, f64::NAN), (1.0, -1.0), (2.0, -3.0)];
        assert_eq!(argmax(&with_nan), Some((1.0, -1.0)));
        assert_eq!(argmin(&with_nan), Some((2.0, -3.0)));
        assert_eq!(argmax(&[]), None);
        assert_eq!(window(&C, 0.5, 3.0), [(1.0, 2.0), (3.0, 0.0)]);
        assert_eq!(zip(&[1.0, 2.0], &[3.0, 4.0]), [(1.0, 3.0), (2.0, 4.0)]);
    }
}
