//! The factor by which tests stretch their wall-clock limits: `TETHERPLAN_TEST_TIME_SCALE`
//! (default 1), which `scripts/memcheck.sh` sets because everything runs 20–50 times slower
//! under valgrind.

/// The factor from `TETHERPLAN_TEST_TIME_SCALE` (1 when unset, unparsable or below 1).
pub fn time_scale() -> f64 {
    std::env::var("TETHERPLAN_TEST_TIME_SCALE")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|s| *s >= 1.0)
        .unwrap_or(1.0)
}
