//! Compact encodings of the page's numbers.

use base64::Engine as _;
use tetherplan::math::Iso3;

/// `values` as little-endian `f32`, base64-encoded (read in the page as a `Float32Array`).
pub(super) fn floats_base64(values: impl IntoIterator<Item = f64>) -> String {
    let bytes: Vec<u8> = values
        .into_iter()
        .flat_map(|v| (v as f32).to_le_bytes())
        .collect();
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// A pose as `[x, y, z, qx, qy, qz, qw]`.
pub(super) fn pose_array(pose: &Iso3) -> [f64; 7] {
    let t = pose.translation.vector;
    let q = pose.rotation.quaternion();
    [t.x, t.y, t.z, q.i, q.j, q.k, q.w]
}
