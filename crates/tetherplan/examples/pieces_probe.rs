use tetherplan::collision::mesh_pieces;
use tetherplan::robot::mesh::{load_convex_mesh, load_mesh};
fn main() {
    let path = std::path::PathBuf::from(std::env::args().nth(1).unwrap());
    let (_, tris) = load_mesh(&path, [1.0; 3]).unwrap();
    println!("{} triangles", tris.len());
    let hull = load_convex_mesh(&path, [1.0; 3]).unwrap();
    let t = std::time::Instant::now();
    let pieces = mesh_pieces(&path, [1.0; 3], &hull).unwrap();
    println!("{} pieces in {:?}", pieces.len(), t.elapsed());
}
