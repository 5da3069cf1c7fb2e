//! Closed-form distances between points and segments, at the bottom of the collision layers.

use crate::math::Point3;
use parry3d_f64::query::details::closest_points_segment_segment_with_locations_nD;
use parry3d_f64::shape::Segment;

/// Squared distance from `p` to the segment `[a, b]`.
#[inline]
pub(super) fn segment_distance_squared(p: &Point3, a: &Point3, b: &Point3) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm_squared()
}

/// Squared distance between the segments `[a0, a1]` and `[b0, b1]`.
#[inline]
pub(super) fn segments_distance_squared(a0: &Point3, a1: &Point3, b0: &Point3, b1: &Point3) -> f64 {
    let (la, lb) = closest_points_segment_segment_with_locations_nD((a0, a1), (b0, b1));
    let pa = Segment::new(*a0, *a1).point_at(&la);
    let pb = Segment::new(*b0, *b1).point_at(&lb);
    (pa - pb).norm_squared()
}
