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

/// The indices `0..n` in an order that spreads the first ones over the whole range: the
/// last, the first, then the odd multiples of each power of two, largest first (`n = 9`:
/// 8, 0, 4, 2, 6, 1, 3, 5, 7). A path's states tested in this order meet an invalid stretch
/// sooner than from one end, and a valid path costs the same.
pub fn spread_order(n: usize) -> impl Iterator<Item = usize> {
    let last = n.saturating_sub(1);
    let ends = [last, 0].into_iter().take(n.min(2));
    let strides = std::iter::successors(Some(last.next_power_of_two() / 2), |&s| {
        (s > 1).then_some(s / 2)
    })
    .filter(|&s| s > 0);
    ends.chain(strides.flat_map(move |s| (s..last).step_by(2 * s)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spread_order_visits_every_index_once() {
        assert_eq!(
            spread_order(9).collect::<Vec<_>>(),
            [8, 0, 4, 2, 6, 1, 3, 5, 7]
        );
        for n in 0..70 {
            let mut seen: Vec<usize> = spread_order(n).collect();
            seen.sort();
            assert_eq!(seen, (0..n).collect::<Vec<_>>(), "n = {n}");
        }
    }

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
