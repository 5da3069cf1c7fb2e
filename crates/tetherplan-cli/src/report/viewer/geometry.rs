//! The scene's geometry for the page: every robot link, the tool and the static obstacles
//! as the shapes the collision checks use (boxes, spheres, cylinders, capsules; meshes as
//! their convex hulls, sent as triangle lists).

use super::encode::{floats_base64, pose_array};
use parry3d_f64::shape::{Shape, TypedShape};
use serde::Serialize;
use tetherplan::error::{Error, Result};
use tetherplan::math::{Iso3, UnitQuat, Vec3};
use tetherplan::world::World;

/// What a body is, which decides its colour on the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum Role {
    /// A robot link that a joint moves.
    Arm,
    /// A robot link fixed to the root (torso, table, arm bases).
    Fixed,
    /// The tool.
    Tool,
    /// A static obstacle of the scene.
    Obstacle,
}

/// One shape in its body's frame, in three.js terms: cylinders and capsules lie along the
/// local y axis (as in parry).
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub(super) enum ShapeJson {
    /// A box with full side lengths.
    Box { size: [f64; 3], pose: [f64; 7] },
    /// A sphere.
    Sphere { radius: f64, pose: [f64; 7] },
    /// A cylinder along y.
    Cylinder {
        radius: f64,
        length: f64,
        pose: [f64; 7],
    },
    /// A capsule along y; `length` between the two hemisphere centres.
    Capsule {
        radius: f64,
        length: f64,
        pose: [f64; 7],
    },
    /// Triangles: base64 little-endian `f32`, 9 per triangle.
    Mesh { triangles: String, pose: [f64; 7] },
}

/// A rigid body of the page: either fixed (`pose`) or moving (index `moving` into the
/// per-frame poses).
#[derive(Debug, Clone, Serialize)]
pub(super) struct Body {
    pub name: String,
    pub role: Role,
    pub moving: Option<usize>,
    pub pose: Option<[f64; 7]>,
    pub shapes: Vec<ShapeJson>,
}

/// The bodies of `world` with the robot at configuration `q`, and the robot links that
/// move (in the order of their `moving` index; the tool comes after them).
pub(super) fn bodies(world: &World, q: &[f64]) -> Result<(Vec<Body>, Vec<usize>)> {
    let robot = world.robot();
    let poses = world.link_poses(q);
    let moved = robot.links_moved_by(robot.dof_joints());
    let mut moving = Vec::new();
    let mut bodies = Vec::new();
    for (l, link) in robot.links().iter().enumerate() {
        if link.collision.is_empty() {
            continue;
        }
        let mut shapes = Vec::new();
        for shape in &link.collision {
            push_shape(&*shape.shape, &shape.origin, &link.name, &mut shapes)?;
        }
        let is_moving = moved.contains(&l);
        if is_moving {
            moving.push(l);
        }
        bodies.push(Body {
            name: link.name.clone(),
            role: if is_moving { Role::Arm } else { Role::Fixed },
            moving: is_moving.then(|| moving.len() - 1),
            pose: (!is_moving).then(|| pose_array(&poses[l])),
            shapes,
        });
    }
    let mut shapes = Vec::new();
    for shape in &world.tool().shapes {
        push_shape(
            &*shape.shape,
            &shape.origin,
            &world.tool().name,
            &mut shapes,
        )?;
    }
    bodies.push(Body {
        name: world.tool().name.clone(),
        role: Role::Tool,
        moving: Some(moving.len()),
        pose: None,
        shapes,
    });
    for obstacle in world.obstacles() {
        let mut shapes = Vec::new();
        push_shape(
            &*obstacle.shape,
            &Iso3::identity(),
            &obstacle.name,
            &mut shapes,
        )?;
        bodies.push(Body {
            name: obstacle.name.clone(),
            role: Role::Obstacle,
            moving: None,
            pose: Some(pose_array(&obstacle.pose)),
            shapes,
        });
    }
    Ok((bodies, moving))
}

/// Appends `shape` placed at `pose` (in its body's frame); compounds become their parts.
/// Fails with [`Error::Robot`] naming `owner` for a shape type the page cannot draw.
fn push_shape(shape: &dyn Shape, pose: &Iso3, owner: &str, out: &mut Vec<ShapeJson>) -> Result<()> {
    let p = pose_array(pose);
    let json = match shape.as_typed_shape() {
        TypedShape::Cuboid(c) => ShapeJson::Box {
            size: (c.half_extents * 2.0).into(),
            pose: p,
        },
        TypedShape::Ball(b) => ShapeJson::Sphere {
            radius: b.radius,
            pose: p,
        },
        TypedShape::Cylinder(c) => ShapeJson::Cylinder {
            radius: c.radius,
            length: 2.0 * c.half_height,
            pose: p,
        },
        TypedShape::Capsule(c) => {
            let axis = c.segment.b - c.segment.a;
            let turn = UnitQuat::rotation_between(&Vec3::y(), &axis).unwrap_or_else(|| {
                UnitQuat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI)
            });
            let centre = nalgebra::Translation3::from(c.segment.a.coords + axis / 2.0);
            ShapeJson::Capsule {
                radius: c.radius,
                length: axis.norm(),
                pose: pose_array(&(pose * Iso3::from_parts(centre, turn))),
            }
        }
        TypedShape::ConvexPolyhedron(hull) => {
            let (vertices, triangles) = hull.to_trimesh();
            mesh(&vertices, &triangles, p)
        }
        TypedShape::TriMesh(m) => mesh(m.vertices(), m.indices(), p),
        TypedShape::Compound(compound) => {
            for (part_pose, part) in compound.shapes() {
                push_shape(&**part, &(pose * part_pose), owner, out)?;
            }
            return Ok(());
        }
        _ => {
            return Err(Error::Robot(format!(
                "`{owner}`: the viewer cannot draw a {:?} shape",
                shape.shape_type()
            )))
        }
    };
    out.push(json);
    Ok(())
}

fn mesh(
    vertices: &[tetherplan::math::Point3],
    triangles: &[[u32; 3]],
    pose: [f64; 7],
) -> ShapeJson {
    let corners = triangles
        .iter()
        .flatten()
        .map(|&i| vertices[i as usize])
        .flat_map(|v| [v.x, v.y, v.z]);
    ShapeJson::Mesh {
        triangles: floats_base64(corners),
        pose,
    }
}
