//! Joint-space interpolation of planned paths.

/// `path` with states inserted so that no joint moves more than `max_step` between two
/// consecutive waypoints; the original waypoints are kept.
pub fn densify(path: &[Vec<f64>], max_step: f64) -> Vec<Vec<f64>> {
    let mut out = Vec::with_capacity(path.len());
    for (k, q) in path.iter().enumerate() {
        if let Some(previous) = k.checked_sub(1).map(|i| &path[i]) {
            let gap = q
                .iter()
                .zip(previous)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let steps = (gap / max_step).ceil().max(1.0) as usize;
            for s in 1..steps {
                let t = s as f64 / steps as f64;
                out.push(
                    previous
                        .iter()
                        .zip(q)
                        .map(|(a, b)| a + (b - a) * t)
                        .collect(),
                );
            }
        }
        out.push(q.clone());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inserts_states_up_to_the_step() {
        let path = vec![vec![0.0, 0.0], vec![1.0, 0.1]];
        let dense = densify(&path, 0.3);
        assert_eq!(dense.len(), 5);
        assert_eq!(dense[0], path[0]);
        assert_eq!(dense[4], path[1]);
        assert!(dense.windows(2).all(|w| (w[1][0] - w[0][0]) <= 0.3 + 1e-12));
    }
}
