//! The on-disk cache of sampled allowed-collision matrices. One test in its own binary: it
//! sets `XDG_CACHE_HOME`, which is global to the process.

// Shared with the other collision test binaries; this one uses only part of it.
#[allow(dead_code)]
mod collision_support;

use collision_support::folding_arm;
use tetherplan::collision::{Acm, AllowReason};

#[test]
fn sampled_matrix_cache_round_trip() {
    let dir =
        std::env::temp_dir().join(format!("tetherplan-acm-cache-test-{}", std::process::id()));
    std::env::set_var("XDG_CACHE_HOME", &dir);
    let robot = folding_arm();
    let base = Acm::adjacent(&robot);
    let computed = Acm::sampled_cached(&robot, base.clone(), 300, 11).unwrap();
    assert_eq!(
        computed,
        Acm::sample_never_colliding(&robot, base.clone(), 300, 11).unwrap()
    );
    let entries: Vec<_> = std::fs::read_dir(dir.join("tetherplan"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(entries.len(), 1, "{entries:?}");
    let file = &entries[0];
    assert!(file.extension().is_some_and(|e| e == "srdf"), "{file:?}");

    // The second call reads the entry: doctor it to tell it from a recomputation.
    let mut doctored = computed.clone();
    doctored.allow_because(0, 2, AllowReason::User);
    assert_ne!(doctored, computed);
    std::fs::write(file, doctored.to_srdf(&robot)).unwrap();
    assert_eq!(
        Acm::sampled_cached(&robot, base.clone(), 300, 11).unwrap(),
        doctored
    );

    // Other samples or seed: another entry.
    let other = Acm::sampled_cached(&robot, base.clone(), 300, 12).unwrap();
    assert_eq!(other, computed);
    assert_eq!(
        std::fs::read_dir(dir.join("tetherplan")).unwrap().count(),
        2
    );

    // A corrupt entry is recomputed and rewritten.
    std::fs::write(file, "<robot").unwrap();
    assert_eq!(
        Acm::sampled_cached(&robot, base.clone(), 300, 11).unwrap(),
        computed
    );
    assert_eq!(Acm::from_srdf_file(&robot, file).unwrap(), computed);

    // No writable cache directory: computed all the same.
    std::env::set_var("XDG_CACHE_HOME", "/proc/no-such-dir");
    std::env::set_var("HOME", "/proc/no-such-home");
    assert_eq!(
        Acm::sampled_cached(&robot, base, 300, 11).unwrap(),
        computed
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
