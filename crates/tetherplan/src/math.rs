//! Math types shared by the whole crate (nalgebra, `f64`).

/// A rigid transform (rotation and translation).
pub type Iso3 = nalgebra::Isometry3<f64>;
/// A 3-vector.
pub type Vec3 = nalgebra::Vector3<f64>;
/// A 3-D point.
pub type Point3 = nalgebra::Point3<f64>;
/// A unit quaternion (rotation).
pub type UnitQuat = nalgebra::UnitQuaternion<f64>;
/// A unit 3-vector.
pub type UnitVec3 = nalgebra::Unit<nalgebra::Vector3<f64>>;

/// Rotation from roll, pitch, yaw (radians; fixed axes x, then y, then z, as in URDF `rpy`).
pub fn rpy(roll: f64, pitch: f64, yaw: f64) -> UnitQuat {
    UnitQuat::from_euler_angles(roll, pitch, yaw)
}

/// Transform from a translation and URDF-style roll, pitch, yaw.
pub fn iso_xyz_rpy(xyz: [f64; 3], rpy_angles: [f64; 3]) -> Iso3 {
    Iso3::from_parts(
        nalgebra::Translation3::new(xyz[0], xyz[1], xyz[2]),
        rpy(rpy_angles[0], rpy_angles[1], rpy_angles[2]),
    )
}
