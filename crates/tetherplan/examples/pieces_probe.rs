use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{SharedShape, TriMesh, TriMeshFlags};
use parry3d_f64::transformation::vhacd::{VHACDParameters, VHACD};
use rand::{Rng, SeedableRng};
use tetherplan::math::{Iso3, Point3};
fn main() {
    let path = std::path::PathBuf::from(std::env::args().nth(1).unwrap());
    let (points, tris) = tetherplan::robot::mesh::load_mesh(&path, [1.0; 3]).unwrap();
    let mesh = TriMesh::with_flags(points.clone(), tris.clone(), TriMeshFlags::ORIENTED).unwrap();
    let winding = |p: &Point3| -> f64 {
        tris.iter().map(|t| {
            let [a, b, c] = t.map(|i| points[i as usize] - p);
            let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
            let num = a.dot(&b.cross(&c));
            let den = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
            2.0 * num.atan2(den)
        }).sum::<f64>() / (4.0 * std::f64::consts::PI)
    };
    let aabb = mesh.local_aabb();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut hist = std::collections::BTreeMap::new();
    for _ in 0..400 {
        let p = Point3::new(rng.random_range(aabb.mins.x..aabb.maxs.x), rng.random_range(aabb.mins.y..aabb.maxs.y), rng.random_range(aabb.mins.z..aabb.maxs.z));
        let w = winding(&p);
        *hist.entry((w * 10.0).round() as i64).or_insert(0) += 1;
    }
    println!("winding x10 histogram: {hist:?}");
    for (res, conc) in [(64u32, 0.01), (64, 0.0025)] {
        let t = std::time::Instant::now();
        let params = VHACDParameters { resolution: res, concavity: conc, ..Default::default() };
        let d = VHACD::decompose(&params, &points, &tris, true);
        let pieces: Vec<SharedShape> = d.compute_exact_convex_hulls(&points, &tris).into_iter().filter_map(|(v, _)| SharedShape::convex_hull(&v)).collect();
        let el = t.elapsed();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let aabb = mesh.local_aabb();
        let (mut far, mut bad, mut worst) = (0, 0, 0.0f64);
        let mut cover = 0.0f64;
        for _ in 0..1500 {
            let p = Point3::new(rng.random_range(aabb.mins.x..aabb.maxs.x), rng.random_range(aabb.mins.y..aabb.maxs.y), rng.random_range(aabb.mins.z..aabb.maxs.z));
            let pr = mesh.project_local_point(&p, false);
            let w = winding(&p);
            if w >= 0.5 { cover = cover.max(pieces.iter().map(|s| s.distance_to_point(&Iso3::identity(), &p, true)).fold(f64::INFINITY, f64::min)); }
            if w < 0.5 { let dist = (pr.point - p).norm(); if dist > 0.005 { far += 1;
                if pieces.iter().any(|s| s.contains_point(&Iso3::identity(), &p)) { bad += 1; worst = worst.max(dist); } } }
        }
        println!("res {res} conc {conc}: {} pieces in {el:?}; far {far} bad {bad} worst {worst:.4} inside-uncovered {cover:.5}", pieces.len());
    }
}
