//! Analysis of free-surface records η(t) (gauge time series), as done on laboratory
//! flume data.
//!
//! * [`zero_up_crossing`]: individual waves between successive up-crossings of the mean
//!   level (Goda 2010, *Random Seas and Design of Maritime Structures*, §2.1), with a
//!   hysteresis band of ±0.1 σ_η so that ripples at the mean level do not split a wave.
//!   Each wave's height is crest − trough (the largest and smallest sample, refined by a
//!   parabola through the extreme sample and its neighbours), its period the time between
//!   its up-crossings (linearly interpolated). Means over the waves in a window are
//!   returned.
//! * [`phase_lag`]: the delay τ ∈ [0, T) of one record behind another, from the maximum of
//!   their cross-correlation over one period, refined by a parabola; [`celerity`]: the
//!   phase speed from the lags along a line of gauges (spacing below one wavelength, so
//!   that each lag is the travel time), by a least-squares fit of x against the
//!   accumulated travel time; wavelength L = c T.
//! * [`crest`]: the time and height of the highest sample in a window; [`pulse_arrival`]:
//!   the arrival time of a pulse (a solitary wave) as the centroid of η − ½ η_max over the
//!   contiguous part of the pulse above ½ η_max, which, unlike the time of the highest sample,
//!   is not thrown about by noise on a flat crest; [`linear_fit`] of arrival times against
//!   x gives the crest speed.
//! * [`break_point`]: the maximum of a wave-height envelope H(x) over gauges, refined by a
//!   parabola (the break point of a shoaling wave; the depth there comes from the bed).
//! * [`phase_average`] and [`align_periodic`]: the mean profile of a periodic record over
//!   one period, and its best circular alignment with a reference profile.
//! * [`first_harmonic`]: the complex amplitude of a record at one frequency (least squares);
//!   [`two_wave_split`]: two waves of one frequency and different wavenumbers along a line
//!   of gauges (least squares); [`incident_reflected`]: with ±k, the incident and reflected
//!   wave heights (Mansard & Funke 1980), for the reflection coefficient of an absorber;
//!   with the bound (n k) and free (linear, at n ω) wavenumbers of a harmonic, the free
//!   harmonics a wavemaker leaves.
//!
//! All functions skip non-finite samples (a dry gauge writes NaN). Units: t in s, η and x
//! in m.

/// Mean statistics of the waves of a record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveStats {
    /// Number of whole waves (between up-crossings).
    pub waves: usize,
    /// Mean wave height H (m).
    pub height: f64,
    /// Largest wave height (m).
    pub height_max: f64,
    /// Mean crest elevation η_c (m).
    pub crest: f64,
    /// Mean trough elevation η_t (m).
    pub trough: f64,
    /// Mean period (s).
    pub period: f64,
    /// Mean level of the record over the waves (m).
    pub mean_level: f64,
}

/// The finite samples of (t, y) with t0 ≤ t ≤ t1.
pub fn window(t: &[f64], y: &[f64], t0: f64, t1: f64) -> (Vec<f64>, Vec<f64>) {
    t.iter()
        .zip(y)
        .filter(|(&ti, &yi)| ti >= t0 && ti <= t1 && ti.is_finite() && yi.is_finite())
        .map(|(&ti, &yi)| (ti, yi))
        .unzip()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Refines an extreme at sample i by the parabola through i − 1, i, i + 1: (t, y).
fn parabolic_peak(t: &[f64], y: &[f64], i: usize) -> (f64, f64) {
    if i == 0 || i + 1 >= y.len() {
        return (t[i], y[i]);
    }
    let (y0, y1, y2) = (y[i - 1], y[i], y[i + 1]);
    let denom = y0 - 2.0 * y1 + y2;
    let h = 0.5 * (t[i + 1] - t[i - 1]);
    if denom == 0.0 || !h.is_finite() {
        return (t[i], y1);
    }
    let s = (0.5 * (y0 - y2) / denom).clamp(-1.0, 1.0);
    (t[i] + s * h, y1 - 0.25 * (y0 - y2) * s)
}

/// Times (s) of the up-crossings of `level` by (t, y) (finite samples, increasing t), with a
/// hysteresis: after a crossing the signal must fall below `level − band` before the next.
pub fn up_crossings(t: &[f64], y: &[f64], level: f64, band: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut armed = false;
    for i in 1..y.len() {
        if y[i - 1] < level - band {
            armed = true;
        }
        if armed && y[i - 1] < level && y[i] >= level {
            let f = (level - y[i - 1]) / (y[i] - y[i - 1]);
            out.push(t[i - 1] + f * (t[i] - t[i - 1]));
            armed = false;
        }
    }
    out
}

/// Zero-up-crossing analysis of the record (t, η) over [t0, t1] (s); `None` without a whole
/// wave.
pub fn zero_up_crossing(t: &[f64], eta: &[f64], t0: f64, t1: f64) -> Option<WaveStats> {
    let (t, y) = window(t, eta, t0, t1);
    if y.len() < 4 {
        return None;
    }
    let level = mean(&y);
    let sd = (y.iter().map(|v| (v - level) * (v - level)).sum::<f64>() / y.len() as f64).sqrt();
    let ups = up_crossings(&t, &y, level, 0.1 * sd);
    if ups.len() < 2 {
        return None;
    }
    let (mut hs, mut cs, mut ts, mut ps, mut levels) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for w in ups.windows(2) {
        let idx: Vec<usize> = (0..t.len())
            .filter(|&i| t[i] >= w[0] && t[i] < w[1])
            .collect();
        if idx.len() < 2 {
            continue;
        }
        let imax = *idx.iter().max_by(|&&a, &&b| y[a].total_cmp(&y[b])).unwrap();
        let imin = *idx.iter().min_by(|&&a, &&b| y[a].total_cmp(&y[b])).unwrap();
        let crest = parabolic_peak(&t, &y, imax).1;
        let trough = parabolic_peak(&t, &y, imin).1;
        hs.push(crest - trough);
        cs.push(crest);
        ts.push(trough);
        ps.push(w[1] - w[0]);
        levels.extend(idx.iter().map(|&i| y[i]));
    }
    if hs.is_empty() {
        return None;
    }
    Some(WaveStats {
        waves: hs.len(),
        height: mean(&hs),
        height_max: hs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        crest: mean(&cs),
        trough: mean(&ts),
        period: mean(&ps),
        mean_level: mean(&levels),
    })
}

/// Linear interpolation of (t, y) at `at` (t increasing, clamped at the ends).
fn interp(t: &[f64], y: &[f64], at: f64) -> f64 {
    let k = t.partition_point(|&x| x <= at);
    if k == 0 {
        return y[0];
    }
    if k >= t.len() {
        return y[t.len() - 1];
    }
    let f = (at - t[k - 1]) / (t[k] - t[k - 1]);
    y[k - 1] + f * (y[k] - y[k - 1])
}

/// The delay τ ∈ [0, `period`) (s) of record `b` behind record `a` (same times `t`) over
/// [t0, t1], from the maximum of their cross-correlation; `None` if the window holds less
/// than two periods of data.
pub fn phase_lag(t: &[f64], a: &[f64], b: &[f64], period: f64, t0: f64, t1: f64) -> Option<f64> {
    let (ta, ya) = window(t, a, t0, t1);
    let (tb, yb) = window(t, b, t0, t1);
    if ta.len() < 8 || tb.len() < 8 || !(period.is_finite() && period > 0.0) {
        return None;
    }
    let start = ta[0].max(tb[0]);
    let stop = ta[ta.len() - 1].min(tb[tb.len() - 1]);
    if stop - start < 2.0 * period {
        return None;
    }
    // Uniform resampling at the mean sample spacing, at most T/200, with a whole number of
    // steps per period; the correlation runs over a whole number of periods, so that for
    // periodic records it has no bias from a partial period.
    let dt0 = ((stop - start) / (ta.len() as f64)).min(period / 200.0);
    let lags = (period / dt0).round().max(4.0) as usize;
    let dt = period / lags as f64;
    let n = ((stop - start) / dt).floor() as usize;
    let ra: Vec<f64> = (0..n)
        .map(|i| interp(&ta, &ya, start + i as f64 * dt))
        .collect();
    let rb: Vec<f64> = (0..n)
        .map(|i| interp(&tb, &yb, start + i as f64 * dt))
        .collect();
    let (ma, mb) = (mean(&ra), mean(&rb));
    let m = (n.checked_sub(lags + 2)? / lags) * lags;
    if m == 0 {
        return None;
    }
    let corr = |lag: usize| -> f64 {
        (0..m)
            .map(|i| (ra[i] - ma) * (rb[i + lag] - mb))
            .sum::<f64>()
    };
    let c: Vec<f64> = (0..=lags + 1).map(corr).collect();
    let best = (0..lags).max_by(|&i, &j| c[i].total_cmp(&c[j]))?;
    let prev = if best == 0 { c[lags] } else { c[best - 1] };
    let (c0, c1, c2) = (prev, c[best], c[best + 1]);
    let denom = c0 - 2.0 * c1 + c2;
    let s = if denom < 0.0 {
        (0.5 * (c0 - c2) / denom).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    Some(((best as f64 + s) * dt).rem_euclid(period))
}

/// Phase speed (m/s) along gauges at increasing `x` (m) with records `series` (same times
/// `t`), from the successive phase lags over [t0, t1]; the gauge spacing must be below one
/// wavelength. `None` with fewer than two gauges or no lag.
pub fn celerity(
    x: &[f64],
    t: &[f64],
    series: &[&[f64]],
    period: f64,
    t0: f64,
    t1: f64,
) -> Option<f64> {
    if x.len() < 2 || x.len() != series.len() {
        return None;
    }
    let mut travel = vec![0.0];
    for k in 1..x.len() {
        let lag = phase_lag(t, series[k - 1], series[k], period, t0, t1)?;
        travel.push(travel[k - 1] + lag);
    }
    linear_fit(&travel, x).map(|(slope, _)| slope)
}

/// The highest finite sample of (t, η) in [t0, t1], refined by a parabola: (t, η).
pub fn crest(t: &[f64], eta: &[f64], t0: f64, t1: f64) -> Option<(f64, f64)> {
    let (t, y) = window(t, eta, t0, t1);
    let i = (0..y.len()).max_by(|&a, &b| y[a].total_cmp(&y[b]))?;
    Some(parabolic_peak(&t, &y, i))
}

/// The arrival time (s) and height (m) of the pulse around the highest finite sample of
/// (t, η) in [t0, t1]: the time is the centroid of the weights η − f η_max over the
/// contiguous samples around the maximum with η > f η_max (f = `fraction`, e.g. ½); the
/// height is that of [`crest`].
pub fn pulse_arrival(
    t: &[f64],
    eta: &[f64],
    t0: f64,
    t1: f64,
    fraction: f64,
) -> Option<(f64, f64)> {
    let (t, y) = window(t, eta, t0, t1);
    let i = (0..y.len()).max_by(|&a, &b| y[a].total_cmp(&y[b]))?;
    let peak = parabolic_peak(&t, &y, i).1;
    let thr = fraction * y[i];
    let mut lo = i;
    while lo > 0 && y[lo - 1] > thr {
        lo -= 1;
    }
    let mut hi = i;
    while hi + 1 < y.len() && y[hi + 1] > thr {
        hi += 1;
    }
    let (mut sw, mut swt) = (0.0, 0.0);
    for k in lo..=hi {
        let w = y[k] - thr;
        sw += w;
        swt += w * t[k];
    }
    if sw > 0.0 {
        Some((swt / sw, peak))
    } else {
        Some((t[i], peak))
    }
}

/// Least-squares line y = a x + b through the finite points: (a, b).
pub fn linear_fit(x: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(&a, &b)| (a, b))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx == 0.0 {
        return None;
    }
    let a = sxy / sxx;
    Some((a, my - a * mx))
}

/// The maximum of a wave-height envelope `height`(x) at gauges `x` (increasing), refined
/// by a parabola through the largest value and its neighbours: (x_b, H_b).
pub fn break_point(x: &[f64], height: &[f64]) -> Option<(f64, f64)> {
    let (x, h): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(height)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(&a, &b)| (a, b))
        .unzip();
    let i = (0..h.len()).max_by(|&a, &b| h[a].total_cmp(&h[b]))?;
    Some(parabolic_peak(&x, &h, i))
}

/// The mean of (t, η) over [t0, t1] in `bins` equal phase bins of one `period` (phase 0 at
/// t0): bin k covers phases [k, k + 1) T / bins. Bins without samples are NaN.
pub fn phase_average(
    t: &[f64],
    eta: &[f64],
    period: f64,
    t0: f64,
    t1: f64,
    bins: usize,
) -> Vec<f64> {
    let (t, y) = window(t, eta, t0, t1);
    let mut sum = vec![0.0; bins];
    let mut n = vec![0usize; bins];
    for (ti, yi) in t.iter().zip(&y) {
        let ph = ((ti - t0) / period).rem_euclid(1.0);
        let k = ((ph * bins as f64) as usize).min(bins - 1);
        sum[k] += yi;
        n[k] += 1;
    }
    sum.iter()
        .zip(&n)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect()
}

/// The circular shift s (bins) that best aligns `profile` with `reference` (same length),
/// i.e. minimises the RMS of profile[(k + s) mod n] − reference[k] over finite bins, and that
/// RMS (m): (s, rms).
pub fn align_periodic(profile: &[f64], reference: &[f64]) -> Option<(usize, f64)> {
    let n = profile.len();
    if n == 0 || reference.len() != n {
        return None;
    }
    (0..n)
        .filter_map(|s| {
            let d: Vec<f64> = (0..n)
                .map(|k| profile[(k + s) % n] - reference[k])
                .filter(|v| v.is_finite())
                .collect();
            if d.is_empty() {
                None
            } else {
                Some((
                    s,
                    (d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64).sqrt(),
                ))
            }
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The first harmonic of (t, η) at angular frequency `omega` (rad/s) over [t0, t1], by least
/// squares on η ≈ a cos ωt + b sin ωt + c: the complex amplitude Z = a − i b (m), so that
/// η₁ = Re(Z e^{iωt}), as (Re Z, Im Z). `None` with fewer than five samples or a singular
/// fit (a window much shorter than a period).
pub fn first_harmonic(t: &[f64], eta: &[f64], omega: f64, t0: f64, t1: f64) -> Option<(f64, f64)> {
    let (t, y) = window(t, eta, t0, t1);
    if t.len() < 5 {
        return None;
    }
    // Normal equations M p = r of the basis (cos, sin, 1).
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for (ti, yi) in t.iter().zip(&y) {
        let f = [(omega * ti).cos(), (omega * ti).sin(), 1.0];
        for a in 0..3 {
            r[a] += f[a] * yi;
            for b in 0..3 {
                m[a][b] += f[a] * f[b];
            }
        }
    }
    let p = crate::math::solve3(m, r)?;
    Some((p[0], -p[1]))
}

/// Two waves of one frequency along a line of gauges, by least squares: the harmonics Z_j of
/// the records at gauges x_j ([`first_harmonic`] over [t0, t1] at `omega`, rad/s) are fitted
/// by Z_j ≈ A e^{−i k_a x_j} + B e^{−i k_b x_j}, a wave of wavenumber k_a and one of k_b
/// (rad/m; negative for a wave travelling towards −x). Returns the complex amplitudes A and
/// B (m) as (re, im) pairs, so that the first wave is Re(A e^{i(ωt − k_a x)}). `None` with
/// fewer than two gauges, a gauge without a harmonic, or gauges that cannot tell the two
/// waves apart (all phases (k_a − k_b) x_j equal modulo 2π).
pub fn two_wave_split(
    x: &[f64],
    t: &[f64],
    series: &[&[f64]],
    omega: f64,
    (k_a, k_b): (f64, f64),
    t0: f64,
    t1: f64,
) -> Option<((f64, f64), (f64, f64))> {
    if x.len() < 2 || series.len() != x.len() {
        return None;
    }
    // Normal equations, with e_a = e^{−i k_a x_j}, e_b = e^{−i k_b x_j} and s = Σ ē_a e_b:
    // [n  s] [A]   [Σ ē_a Z]
    // [s̄  n] [B] = [Σ ē_b Z]
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let add = |a: (f64, f64), b: (f64, f64)| (a.0 + b.0, a.1 + b.1);
    let n = x.len() as f64;
    let (mut s, mut ra, mut rb) = ((0.0, 0.0), (0.0, 0.0), (0.0, 0.0));
    for (xj, rec) in x.iter().zip(series) {
        let z = first_harmonic(t, rec, omega, t0, t1)?;
        let ea_conj = ((k_a * xj).cos(), (k_a * xj).sin());
        let eb_conj = ((k_b * xj).cos(), (k_b * xj).sin());
        s = add(s, mul(ea_conj, (eb_conj.0, -eb_conj.1)));
        ra = add(ra, mul(ea_conj, z));
        rb = add(rb, mul(eb_conj, z));
    }
    let det = n * n - (s.0 * s.0 + s.1 * s.1);
    if det < 1e-9 * n * n {
        return None;
    }
    let sb = mul(s, rb);
    let a = ((n * ra.0 - sb.0) / det, (n * ra.1 - sb.1) / det);
    let sa = mul((s.0, -s.1), ra);
    let b = ((n * rb.0 - sa.0) / det, (n * rb.1 - sa.1) / det);
    Some((a, b))
}

/// Incident and reflected waves along a line of gauges, the least-squares method of Mansard
/// & Funke (1980) for one frequency (Goda & Suzuki 1976 with any number of gauges): the
/// [`two_wave_split`] at ω = 2π/`period` into A e^{−ikx_j}, the wave travelling towards +x,
/// and B e^{ikx_j}, the one travelling back, k (rad/m) the wavenumber. Returns the incident
/// and reflected heights 2|A| and 2|B| (m); the reflection coefficient is their ratio.
/// `None` with fewer than two gauges, a gauge without a harmonic, or gauges whose spacing
/// cannot tell the two waves apart (all a multiple of half a wavelength).
pub fn incident_reflected(
    x: &[f64],
    t: &[f64],
    series: &[&[f64]],
    period: f64,
    k: f64,
    t0: f64,
    t1: f64,
) -> Option<(f64, f64)> {
    let omega = 2.0 * std::f64::consts::PI / period;
    let (a, b) = two_wave_split(x, t, series, omega, (k, -k), t0, t1)?;
    Some((2.0 * a.0.hypot(a.1), 2.0 * b.0.hypot(b.1)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sine(amp: f64, period: f64, phase: f64, dt: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let y = t
            .iter()
            .map(|&t| amp * (2.0 * PI * t / period - phase).sin())
            .collect();
        (t, y)
    }

    #[test]
    fn zero_up_crossing_of_a_sinusoid() {
        let (t, y) = sine(0.025, 1.5, 0.3, 0.02, 2000);
        let s = zero_up_crossing(&t, &y, 5.0, 35.0).unwrap();
        assert!(s.waves >= 18, "{s:?}");
        assert!((s.height - 0.05).abs() < 1e-5, "{s:?}");
        assert!((s.crest - 0.025).abs() < 1e-5 && (s.trough + 0.025).abs() < 1e-5);
        assert!((s.period - 1.5).abs() < 1e-4, "{s:?}");
        assert!(s.mean_level.abs() < 1e-3);
    }

    #[test]
    fn noise_at_the_mean_does_not_split_waves() {
        // A cnoidal-like record: long flat troughs with ripples, short high crests.
        let t: Vec<f64> = (0..3000).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                let ph = (t / 2.0).fract();
                let crest = 0.12 * (-(((ph - 0.5) / 0.08).powi(2))).exp();
                crest - 0.03 + 0.002 * (2.0 * PI * t * 13.0).sin()
            })
            .collect();
        let s = zero_up_crossing(&t, &y, 0.0, 30.0).unwrap();
        assert_eq!(s.waves, 14, "{s:?}");
        assert!((s.period - 2.0).abs() < 0.01, "{s:?}");
        assert!((s.height - 0.124).abs() < 0.005, "{s:?}");
        // No wave at all: None; NaN samples are skipped.
        let flat = vec![0.0; t.len()];
        assert_eq!(zero_up_crossing(&t, &flat, 0.0, 30.0), None);
        let mut holes = y.clone();
        for v in holes.iter_mut().step_by(7) {
            *v = f64::NAN;
        }
        let s2 = zero_up_crossing(&t, &holes, 0.0, 30.0).unwrap();
        assert!((s2.height - s.height).abs() < 0.01);
    }

    #[test]
    fn lag_and_celerity_of_a_progressive_wave() {
        // η = a sin(kx − σt) at gauges 0.5 m apart, c = 1.744 m/s, T = 1.5 s.
        let (period, c) = (1.5, 1.744);
        let x: Vec<f64> = (0..5).map(|k| 5.0 + 0.5 * k as f64).collect();
        let t: Vec<f64> = (0..1500).map(|i| i as f64 * 0.02).collect();
        let rec: Vec<Vec<f64>> = x
            .iter()
            .map(|&x| {
                t.iter()
                    .map(|&t| 0.025 * (2.0 * PI * (x / (c * period) - t / period)).sin())
                    .collect()
            })
            .collect();
        let lag = phase_lag(&t, &rec[0], &rec[1], period, 2.0, 28.0).unwrap();
        assert!((lag - 0.5 / c).abs() < 1e-3, "{lag}");
        let series: Vec<&[f64]> = rec.iter().map(|v| v.as_slice()).collect();
        let cc = celerity(&x, &t, &series, period, 2.0, 28.0).unwrap();
        assert!((cc - c).abs() < 0.005 * c, "{cc}");
        // Too short a window.
        assert_eq!(phase_lag(&t, &rec[0], &rec[1], period, 2.0, 4.0), None);
    }

    #[test]
    fn crest_speed_of_a_solitary_wave() {
        let (h, d, g) = (0.12f64, 0.4f64, 9.81f64);
        let c = (g * (d + h)).sqrt();
        let kappa = (3.0 * h / (4.0 * d.powi(3))).sqrt();
        let t: Vec<f64> = (0..600).map(|i| i as f64 * 0.01).collect();
        let xs = [2.0, 3.0, 4.0, 5.0, 6.0];
        let arrivals: Vec<f64> = xs
            .iter()
            .map(|&x| {
                let y: Vec<f64> = t
                    .iter()
                    .map(|&t| h / (kappa * (x - c * t)).cosh().powi(2))
                    .collect();
                let (tc, hc) = crest(&t, &y, 0.0, 6.0).unwrap();
                assert!((hc - h).abs() < 1e-3 * h, "{hc}");
                tc
            })
            .collect();
        let (speed, _) = linear_fit(&arrivals, &xs).unwrap();
        assert!((speed - c).abs() < 1e-3 * c, "{speed} vs {c}");
        // With noise on the crest, the centroid keeps the speed, the highest sample does not.
        let mut seed = 7u64;
        let mut noise = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.01 * h
        };
        let (mut by_peak, mut by_centroid) = (Vec::new(), Vec::new());
        for &x in &xs {
            let y: Vec<f64> = t
                .iter()
                .map(|&t| h / (kappa * (x - c * t)).cosh().powi(2) + noise())
                .collect();
            by_peak.push(crest(&t, &y, 0.0, 6.0).unwrap().0);
            let (tc, hc) = pulse_arrival(&t, &y, 0.0, 6.0, 0.5).unwrap();
            assert!((hc - h).abs() < 0.01 * h, "{hc}");
            by_centroid.push(tc);
        }
        let (s_c, _) = linear_fit(&by_centroid, &xs).unwrap();
        assert!((s_c - c).abs() < 0.003 * c, "centroid speed {s_c} vs {c}");
        let (s_p, _) = linear_fit(&by_peak, &xs).unwrap();
        assert!(
            (s_p - c).abs() > (s_c - c).abs(),
            "peak {s_p}, centroid {s_c}"
        );
    }

    #[test]
    fn break_point_of_an_envelope() {
        let x: Vec<f64> = (0..30).map(|k| k as f64 * 0.5).collect();
        let h: Vec<f64> = x
            .iter()
            .map(|&x| 0.16 - 0.002 * (x - 6.4).powi(2))
            .collect();
        let (xb, hb) = break_point(&x, &h).unwrap();
        assert!(
            (xb - 6.4).abs() < 1e-9 && (hb - 0.16).abs() < 1e-12,
            "{xb} {hb}"
        );
        let mut with_nan = h.clone();
        with_nan[3] = f64::NAN;
        assert!(break_point(&x, &with_nan).is_some());
        assert_eq!(break_point(&[], &[]), None);
    }

    #[test]
    fn phase_average_and_alignment() {
        let (t, y) = sine(0.02, 2.0, 0.0, 0.01, 2000);
        let p = phase_average(&t, &y, 2.0, 4.0, 19.99, 40);
        let reference: Vec<f64> = (0..40)
            .map(|k| 0.02 * (2.0 * PI * (k as f64 + 0.5) / 40.0 + 1.0).sin())
            .collect();
        let (s, rms) = align_periodic(&p, &reference).unwrap();
        // The reference leads by 1 rad, about 6.4 of 40 bins.
        assert_eq!(s, 6);
        assert!(rms < 0.004, "{rms}");
        // Against the un-shifted sine the error is small at shift 0.
        let same: Vec<f64> = (0..40)
            .map(|k| 0.02 * (2.0 * PI * (k as f64 + 0.5) / 40.0).sin())
            .collect();
        let (s0, rms0) = align_periodic(&p, &same).unwrap();
        assert_eq!(s0, 0);
        assert!(rms0 < 5e-4, "{rms0}");
    }

    #[test]
    fn bound_and_free_second_harmonics_are_told_apart() {
        // η = a₁ cos(ωt − kx) + b cos(2ωt − 2kx) + f cos(2ωt − k_f x + φ) at seven gauges
        // L/4 apart, as in the cnoidal flume (k_f − 2k ≈ 1 /m, a beat of 6.5 m).
        let (period, k, k_f) = (2.0, 1.66, 4.29);
        let omega = 2.0 * PI / period;
        let (a1, b, f, phi) = (0.057, 0.018, 0.005, 2.8);
        let x: Vec<f64> = (0..7).map(|j| 1.89 + 0.945 * j as f64).collect();
        let t: Vec<f64> = (0..1000).map(|i| i as f64 * 0.02).collect();
        let recs: Vec<Vec<f64>> = x
            .iter()
            .map(|&xj| {
                t.iter()
                    .map(|&ti| {
                        a1 * (omega * ti - k * xj).cos()
                            + b * (2.0 * omega * ti - 2.0 * k * xj).cos()
                            + f * (2.0 * omega * ti - k_f * xj + phi).cos()
                    })
                    .collect()
            })
            .collect();
        let series: Vec<&[f64]> = recs.iter().map(|r| r.as_slice()).collect();
        let (zb, zf) =
            two_wave_split(&x, &t, &series, 2.0 * omega, (2.0 * k, k_f), 10.0, 18.0).unwrap();
        // (The window's end samples leak a little of the first harmonic into the fit.)
        assert!((zb.0.hypot(zb.1) - b).abs() < 1e-4, "bound {zb:?}");
        assert!((zf.0.hypot(zf.1) - f).abs() < 1e-4, "free {zf:?}");
        // The free wave's phase at x = 0 is φ: Z = f e^{iφ}.
        assert!((zf.1.atan2(zf.0) - phi).abs() < 0.02);
        // Without the free wave its amplitude is zero; with equal wavenumbers no split.
        let bound_only: Vec<Vec<f64>> = x
            .iter()
            .map(|&xj| {
                t.iter()
                    .map(|&ti| b * (2.0 * omega * ti - 2.0 * k * xj).cos())
                    .collect()
            })
            .collect();
        let series: Vec<&[f64]> = bound_only.iter().map(|r| r.as_slice()).collect();
        let (_, zf) =
            two_wave_split(&x, &t, &series, 2.0 * omega, (2.0 * k, k_f), 10.0, 18.0).unwrap();
        assert!(zf.0.hypot(zf.1) < 1e-6);
        assert!(two_wave_split(&x, &t, &series, 2.0 * omega, (k_f, k_f), 10.0, 18.0).is_none());
    }

    #[test]
    fn first_harmonic_and_incident_reflected_split_of_a_partial_standing_wave() {
        // η = a_I cos(ωt − kx) + a_R cos(ωt + kx + φ) + a second harmonic, at 9 gauges
        // L/4 apart: the split returns 2 a_I and 2 a_R, the harmonic fit ignores 2ω.
        let (period, k) = (1.5, 2.4);
        let omega = 2.0 * PI / period;
        let (ai, ar, phi) = (0.023, 0.0015, 0.7);
        let x: Vec<f64> = (0..9)
            .map(|j| 5.0 + j as f64 * 0.25 * 2.0 * PI / k)
            .collect();
        let t: Vec<f64> = (0..1500).map(|i| i as f64 * 0.02).collect();
        let recs: Vec<Vec<f64>> = x
            .iter()
            .map(|&xj| {
                t.iter()
                    .map(|&ti| {
                        ai * (omega * ti - k * xj).cos()
                            + ar * (omega * ti + k * xj + phi).cos()
                            + 0.004 * (2.0 * omega * ti - 2.0 * k * xj).cos()
                    })
                    .collect()
            })
            .collect();
        let z = first_harmonic(&t, &recs[0], omega, 3.0, 6.0).unwrap();
        let amp = z.0.hypot(z.1);
        let exact = ((ai * (-k * x[0]).cos() + ar * (k * x[0] + phi).cos()).powi(2)
            + (ai * (-k * x[0]).sin() + ar * (k * x[0] + phi).sin()).powi(2))
        .sqrt();
        assert!((amp - exact).abs() < 1e-4, "{amp} vs {exact}");
        let series: Vec<&[f64]> = recs.iter().map(|r| r.as_slice()).collect();
        let (hi, hr) = incident_reflected(&x, &t, &series, period, k, 3.0, 29.0).unwrap();
        assert!((hi - 2.0 * ai).abs() < 2e-5, "incident {hi}");
        assert!((hr - 2.0 * ar).abs() < 2e-5, "reflected {hr}");
        // Without reflection B vanishes; two gauges half a wavelength apart cannot split.
        let (_, hr0) = incident_reflected(
            &x,
            &t,
            &recs.iter().map(|r| r.as_slice()).collect::<Vec<_>>(),
            period,
            -k,
            3.0,
            29.0,
        )
        .unwrap();
        assert!(
            (hr0 - 2.0 * ai).abs() < 2e-5,
            "with k reversed the roles swap: {hr0}"
        );
        let half = [x[0], x[2]];
        assert!(
            incident_reflected(&half, &t, &[&recs[0], &recs[2]], period, k, 3.0, 29.0).is_none()
        );
    }
}
