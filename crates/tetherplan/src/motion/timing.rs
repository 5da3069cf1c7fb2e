//! Time parameterization of joint paths under joint speed limits.

/// Times of the waypoints of `path`, starting at `t0`: each step takes the time the slowest
/// joint needs at its speed limit (constant speed between waypoints, no acceleration limit).
///
/// `max_velocity[i]` is the limit of joint `i` (rad/s or m/s); a non-positive limit is
/// treated as no limit for that joint.
pub fn waypoint_times(path: &[Vec<f64>], max_velocity: &[f64], t0: f64) -> Vec<f64> {
    let mut times = Vec::with_capacity(path.len());
    let mut t = t0;
    for (k, q) in path.iter().enumerate() {
        if k > 0 {
            let previous = &path[k - 1];
            t += q
                .iter()
                .zip(previous)
                .zip(max_velocity)
                .filter(|(_, &v)| v > 0.0)
                .map(|((a, b), v)| (a - b).abs() / v)
                .fold(0.0, f64::max);
        }
        times.push(t);
    }
    times
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slowest_joint_sets_the_pace() {
        let path = vec![vec![0.0, 0.0], vec![1.0, 1.0], vec![1.0, 3.0]];
        let times = waypoint_times(&path, &[0.5, 2.0], 10.0);
        assert_eq!(times, vec![10.0, 12.0, 13.0]);
    }
}
