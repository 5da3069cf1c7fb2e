//! The links' sphere models ([`super::spheres`]) cached on disk, as the sampled collision
//! matrix is: fitting balls to a mesh robot's hulls cuts every hull many times, which a
//! scene load need not repeat.
//!
//! An entry is a text file `spheres-KEY.txt` in the cache folder (see
//! [`Acm::sampled_cached`](super::Acm::sampled_cached)), KEY a stable hash of the robot's
//! collision geometry and of the fitting's settings. It holds one line per ball: link,
//! shape, centre, radius and inner radius. An entry that does not parse, or does not give
//! every shape a ball, or gives a ball a radius that is not finite and positive or an
//! inner radius outside [0, radius], is ignored and rewritten.

use super::disk_cache::{cache_dir, describe_links, fnv1a, write_atomically};
use super::fit::{MAX_BALLS, TOLERANCE};
use super::spheres::{cover, CoverBall, HIT_DEPTH, SLACK};
use crate::math::{Iso3, Point3};
use crate::robot::Robot;
use parry3d_f64::shape::SharedShape;
use std::fmt::Write as _;

/// Bump when the way balls are fitted changes, so that older entries are not read.
const FORMAT: &str = "tetherplan-spheres-v2";

/// The collision shapes of each link, as the model tests them (capsules merged).
pub(super) type LinkShapes = [Vec<(Iso3, SharedShape)>];

/// The covering balls of each shape of each link.
pub(super) type LinkCovers = Vec<Vec<Vec<CoverBall>>>;

/// The covering balls of `shapes`, computed.
pub(super) fn covers_of(shapes: &LinkShapes) -> LinkCovers {
    shapes
        .iter()
        .map(|link| {
            link.iter()
                .map(|(origin, shape)| cover(&**shape, origin))
                .collect()
        })
        .collect()
}

/// The covering balls of `shapes` (the shapes of `robot`'s links), read from the disk cache
/// or computed and written to it. Without a writable cache folder they are just computed.
pub(super) fn cached_covers(robot: &Robot, shapes: &LinkShapes) -> LinkCovers {
    let file = cache_dir().map(|dir| dir.join(format!("spheres-{:016x}.txt", key(robot))));
    if let Some(file) = &file {
        if let Ok(text) = std::fs::read_to_string(file) {
            match parse(&text, shapes) {
                Ok(covers) => return covers,
                Err(e) => tracing::warn!("ignoring cache entry {}: {e}", file.display()),
            }
        }
    }
    let covers = covers_of(shapes);
    if let Some(file) = &file {
        if let Err(e) = write_atomically(file, &to_text(&covers)) {
            tracing::warn!("cannot write cache entry {}: {e}", file.display());
        }
    }
    covers
}

/// Stable hash of the robot's collision geometry and of the fitting's settings.
fn key(robot: &Robot) -> u64 {
    let mut s = format!(
        "{FORMAT}\ntolerance {TOLERANCE:?} balls {MAX_BALLS} slack {SLACK:?} hit {HIT_DEPTH:?}\n"
    );
    describe_links(robot, &mut s);
    fnv1a(s.as_bytes())
}

/// The cache entry of `covers`.
fn to_text(covers: &LinkCovers) -> String {
    let mut s = format!("{FORMAT}\n# link shape x y z radius inner\n");
    for (l, link) in covers.iter().enumerate() {
        for (k, balls) in link.iter().enumerate() {
            for b in balls {
                // Writing to a String cannot fail; f64 `{:?}` is exact.
                let _ = writeln!(
                    s,
                    "{l} {k} {:?} {:?} {:?} {:?} {:?}",
                    b.centre.x, b.centre.y, b.centre.z, b.radius, b.inner
                );
            }
        }
    }
    s
}

/// The covers a cache entry holds for `shapes`, or what is wrong with it.
fn parse(text: &str, shapes: &LinkShapes) -> Result<LinkCovers, String> {
    let mut lines = text.lines().enumerate();
    if lines.next().map(|(_, l)| l) != Some(FORMAT) {
        return Err(format!("first line is not `{FORMAT}`"));
    }
    let mut covers: LinkCovers = shapes.iter().map(|l| vec![Vec::new(); l.len()]).collect();
    for (n, line) in lines {
        if line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        let ball = || -> Option<(usize, usize, CoverBall)> {
            let [l, k, x, y, z, radius, inner] = fields.as_slice() else {
                return None;
            };
            let number = |f: &str| f.parse::<f64>().ok().filter(|v| v.is_finite());
            let ball = CoverBall {
                centre: Point3::new(number(x)?, number(y)?, number(z)?),
                radius: number(radius)?,
                inner: number(inner)?,
            };
            (ball.radius > 0.0 && ball.inner >= 0.0 && ball.inner <= ball.radius).then_some((
                l.parse().ok()?,
                k.parse().ok()?,
                ball,
            ))
        };
        let (l, k, ball) = ball().ok_or_else(|| format!("line {}: not a ball", n + 1))?;
        covers
            .get_mut(l)
            .and_then(|link| link.get_mut(k))
            .ok_or_else(|| format!("line {}: no shape {k} of link {l}", n + 1))?
            .push(ball);
    }
    for (l, link) in covers.iter().enumerate() {
        if let Some(k) = link.iter().position(Vec::is_empty) {
            return Err(format!("no ball for shape {k} of link {l}"));
        }
    }
    Ok(covers)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shapes() -> Vec<Vec<(Iso3, SharedShape)>> {
        vec![
            vec![(
                Iso3::translation(0.0, 0.0, 0.1),
                SharedShape::cuboid(0.1, 0.02, 0.03),
            )],
            Vec::new(),
            vec![
                (Iso3::identity(), SharedShape::ball(0.05)),
                (
                    Iso3::translation(0.2, 0.0, 0.0),
                    SharedShape::cylinder(0.1, 0.03),
                ),
            ],
        ]
    }

    #[test]
    fn an_entry_reads_back_bitwise() {
        let shapes = shapes();
        let covers = covers_of(&shapes);
        assert_eq!(parse(&to_text(&covers), &shapes), Ok(covers));
    }

    #[test]
    fn a_bad_entry_is_refused_with_its_fault() {
        let shapes = shapes();
        let text = to_text(&covers_of(&shapes));
        let fault = |text: &str| parse(text, &shapes).expect_err("refused");
        assert!(fault("other format\n").contains("first line"));
        let missing: String =
            text.lines()
                .filter(|l| !l.starts_with("2 1 "))
                .fold(String::new(), |mut s, l| {
                    s.push_str(l);
                    s.push('\n');
                    s
                });
        assert!(
            fault(&missing).contains("shape 1 of link 2"),
            "{}",
            fault(&missing)
        );
        let extra = format!("{text}5 0 0 0 0 0.1 0\n");
        assert!(fault(&extra).contains("no shape 0 of link 5"));
        for bad in [
            "0 0 0 0 0 -0.1 0",
            "0 0 0 0 NaN 0.1 0",
            "0 0 0 0 0 0.1 0.2",
            "0 0 1 2",
        ] {
            let text = format!("{text}{bad}\n");
            assert!(fault(&text).contains("not a ball"), "{bad}");
        }
    }
}
