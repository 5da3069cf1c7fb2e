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

/// Serializes poses as `{ "xyz": [..], "quat_xyzw": [..] }`, and reads them back.
pub mod pose_json {
    use crate::math::{Iso3, UnitQuat};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    struct PoseJson {
        xyz: [f64; 3],
        quat_xyzw: [f64; 4],
    }

    /// Serializes one pose.
    pub fn serialize<S: Serializer>(pose: &Iso3, serializer: S) -> Result<S::Ok, S::Error> {
        let t = pose.translation.vector;
        let q = pose.rotation.quaternion();
        PoseJson {
            xyz: [t.x, t.y, t.z],
            quat_xyzw: [q.i, q.j, q.k, q.w],
        }
        .serialize(serializer)
    }

    /// Reads one pose; the quaternion is normalized (it must not be zero or non-finite).
    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Iso3, D::Error> {
        let p = PoseJson::deserialize(deserializer)?;
        let [x, y, z, w] = p.quat_xyzw;
        let q = nalgebra::Quaternion::new(w, x, y, z);
        let norm = q.norm();
        if !(norm.is_finite() && norm > 1e-9) || p.xyz.iter().any(|v| !v.is_finite()) {
            return Err(serde::de::Error::custom(format!(
                "pose {:?} {:?} is not finite with a non-zero quaternion",
                p.xyz, p.quat_xyzw
            )));
        }
        Ok(Iso3::from_parts(
            nalgebra::Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
            UnitQuat::new_normalize(q),
        ))
    }
}
