//! Locating peaks between bins: a parabola through a bin and its two neighbours.

/// Offset in [−½, ½] (in bins) of the vertex of the parabola through (−1, a), (0, b), (1, c).
pub fn parabolic_offset(a: f64, b: f64, c: f64) -> f64 {
    let curvature = a - 2.0 * b + c;
    if curvature < 0.0 { (0.5 * (a - c) / curvature).clamp(-0.5, 0.5) } else { 0.0 }
}

/// Fractional index of the first peak of a curve that oscillates about 0, such as a correlation
/// of fluctuations: the positive lobes after the first stretch ≤ 0 (from index 1 on) are
/// candidates, a lobe whose maximum is the last value is cut off and dropped, and the first lobe
/// at least half as high as the highest wins. None if there is no such lobe.
pub fn first_peak(values: &[f64]) -> Option<f64> {
    let n = values.len();
    let mut j = 1;
    while j < n && values[j] > 0.0 {
        j += 1;
    }
    let mut lobes = Vec::new();
    loop {
        while j < n && values[j] <= 0.0 {
            j += 1;
        }
        if j >= n {
            break;
        }
        let start = j;
        while j < n && values[j] > 0.0 {
            j += 1;
        }
        let top = (start..j).max_by(|&a, &b| values[a].total_cmp(&values[b])).expect("a lobe is not empty");
        if top + 1 < n {
            lobes.push(top);
        }
    }
    let highest = lobes.iter().map(|&k| values[k]).fold(0.0, f64::max);
    let top = *lobes.iter().find(|&&k| values[k] >= 0.5 * highest)?;
    Some(top as f64 + parabolic_offset(values[top - 1], values[top], values[top + 1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabola_vertex() {
        // y = −(x − 0.3)²: a = −1.69, b = −0.09, c = −0.49.
        assert!((parabolic_offset(-1.69, -0.09, -0.49) - 0.3).abs() < 1e-12);
        assert_eq!(parabolic_offset(1.0, 0.0, 1.0), 0.0);
    }

    #[test]
    fn first_of_several_lobes() {
        // cos(2π x / 10.4) has peaks at 10.4, 20.8; a small noise lobe near 5 is ignored.
        let mut v: Vec<f64> = (0..30).map(|x| (std::f64::consts::TAU * x as f64 / 10.4).cos()).collect();
        v[5] = 0.05;
        let p = first_peak(&v).unwrap();
        assert!((p - 10.4).abs() < 0.1, "{p}");
        assert_eq!(first_peak(&[1.0, 0.5, -0.5, 0.2]), None);
        assert_eq!(first_peak(&[1.0, 0.5, 0.4]), None);
    }
}
