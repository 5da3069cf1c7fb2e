//! Groups of a link's shapes that lie near each other, each with a ball holding them: the
//! certifier's hierarchy over a concave mesh's convex pieces ([`super::certify`]). A pair of
//! groups whose balls are apart by more than the distance that matters is skipped whole, so
//! a link of hundreds of pieces is tested through the few groups near the other body.
//!
//! The groups are packed by Sort-Tile-Recursive (Leutenegger, Edgington and López, 1997):
//! the shapes sorted along x into slabs, each slab along y into columns, each column along z
//! into runs of the group size. The certifier builds them from its own bounds of the exact
//! shapes; the planner's sphere trees ([`crate::collision`]) are not used.

use crate::math::Point3;

/// Shapes near each other, and a ball (in the link frame) holding each one's ball.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeGroup {
    /// The shapes' indices, in increasing order.
    pub members: Vec<usize>,
    /// The ball's centre.
    pub centre: Point3,
    /// The ball's radius: +∞ when a member's ball is not finite, so the group is never
    /// skipped.
    pub radius: f64,
}

/// The groups of the shapes whose balls are `balls` (`(centre, radius)`, shape `i` being
/// `balls[i]`), about `size` shapes each (at least one): every shape in exactly one group.
///
/// ```
/// use tetherplan::math::Point3;
/// use tetherplan::motion::shape_groups::pack;
/// let balls: Vec<_> = (0..10).map(|i| (Point3::new(i as f64, 0.0, 0.0), 0.5)).collect();
/// let groups = pack(&balls, 4);
/// assert_eq!(groups.iter().map(|g| g.members.len()).sum::<usize>(), 10);
/// assert!(groups.iter().all(|g| g.members.iter().all(|&i| {
///     (balls[i].0 - g.centre).norm() + balls[i].1 <= g.radius
/// })));
/// ```
pub fn pack(balls: &[(Point3, f64)], size: usize) -> Vec<ShapeGroup> {
    let size = size.max(1);
    let count = balls.len().div_ceil(size);
    // Slabs and columns per axis, so that slabs × columns × runs ≈ the group count.
    let tiles = (count as f64).cbrt().ceil().max(1.0) as usize;
    let mut order: Vec<usize> = (0..balls.len()).collect();
    let along =
        |axis: usize| move |a: &usize, b: &usize| balls[*a].0[axis].total_cmp(&balls[*b].0[axis]);
    order.sort_by(along(0));
    let mut groups = Vec::with_capacity(count);
    for slab in order.chunks_mut(size * tiles * tiles) {
        slab.sort_by(along(1));
        for column in slab.chunks_mut(size * tiles) {
            column.sort_by(along(2));
            for run in column.chunks(size) {
                groups.push(group_of(balls, run));
            }
        }
    }
    groups
}

/// The group of the shapes `members`: the ball about the middle of their balls' box.
fn group_of(balls: &[(Point3, f64)], members: &[usize]) -> ShapeGroup {
    let mut members = members.to_vec();
    members.sort_unstable();
    let (mut low, mut high) = (Point3::from([f64::MAX; 3]), Point3::from([f64::MIN; 3]));
    for &i in &members {
        let (centre, radius) = balls[i];
        for k in 0..3 {
            low[k] = low[k].min(centre[k] - radius);
            high[k] = high[k].max(centre[k] + radius);
        }
    }
    let centre = nalgebra::center(&low, &high);
    let mut radius: f64 = 0.0;
    for &i in &members {
        let (at, r) = balls[i];
        let reach = (at - centre).norm() + r;
        if !reach.is_finite() {
            radius = f64::INFINITY;
            break;
        }
        radius = radius.max(reach);
    }
    ShapeGroup {
        members,
        centre,
        // Grown against rounding in the distances that test it.
        radius: radius * (1.0 + 1e-12) + 1e-12,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn every_shape_is_in_one_group_and_inside_its_ball(
            raw in prop::collection::vec((-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64, 0.0..0.5f64), 0..200),
            size in 1usize..30,
        ) {
            let balls: Vec<_> = raw.iter().map(|&(x, y, z, r)| (Point3::new(x, y, z), r)).collect();
            let groups = pack(&balls, size);
            let mut seen = vec![0; balls.len()];
            for group in &groups {
                prop_assert!(!group.members.is_empty() && group.members.len() <= size);
                for &i in &group.members {
                    seen[i] += 1;
                    prop_assert!((balls[i].0 - group.centre).norm() + balls[i].1 <= group.radius);
                }
            }
            prop_assert!(seen.iter().all(|&n| n == 1));
        }
    }

    #[test]
    fn a_shape_without_a_finite_ball_is_never_skipped() {
        let balls = [
            (Point3::origin(), 0.1),
            (Point3::new(1.0, 0.0, 0.0), f64::NAN),
        ];
        assert_eq!(pack(&balls, 2)[0].radius, f64::INFINITY);
    }
}
