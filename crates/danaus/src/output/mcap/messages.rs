//! The MCAP messages as typed serde structs, serialised straight to JSON bytes (no
//! `serde_json::Value` trees): the field names are those of the schemas in
//! [`super::schemas`].

use danaus_lie::{Mat3, Vec3};
use nalgebra::{Rotation3, UnitQuaternion};
use serde::Serialize;

/// An empty JSON array (`[]`) for the primitive lists Danaus does not use.
pub type Empty = [u8; 0];

/// Foxglove `Time`: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: u64,
    /// Nanoseconds, `0..1e9`.
    pub nsec: u32,
}

impl Time {
    /// From nanoseconds since the start of the recording.
    pub fn from_ns(t_ns: u64) -> Self {
        Self {
            sec: t_ns / 1_000_000_000,
            nsec: (t_ns % 1_000_000_000) as u32,
        }
    }
}

/// Foxglove `Vector3` / `Point3`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct V3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl From<&Vec3> for V3 {
    fn from(v: &Vec3) -> Self {
        Self {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

/// Foxglove `Quaternion`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Quat {
    /// i.
    pub x: f64,
    /// j.
    pub y: f64,
    /// k.
    pub z: f64,
    /// Real part.
    pub w: f64,
}

impl From<&Mat3> for Quat {
    fn from(r: &Mat3) -> Self {
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
        Self {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }
    }
}

/// Foxglove `Pose`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Pose {
    /// Position.
    pub position: V3,
    /// Orientation.
    pub orientation: Quat,
}

impl Pose {
    /// A pose at `position` with attitude `r`.
    pub fn new(position: &Vec3, r: &Mat3) -> Self {
        Self {
            position: position.into(),
            orientation: r.into(),
        }
    }

    /// The identity pose.
    pub fn identity() -> Self {
        Self::new(&Vec3::zeros(), &Mat3::identity())
    }
}

/// Foxglove `Color` (components in `[0, 1]`).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Opacity.
    pub a: f64,
}

/// `foxglove.FrameTransform`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct FrameTransform<'a> {
    /// Time of the transform.
    pub timestamp: Time,
    /// Parent frame.
    pub parent_frame_id: &'a str,
    /// Child frame.
    pub child_frame_id: &'a str,
    /// Child origin in the parent frame.
    pub translation: V3,
    /// Child -> parent rotation.
    pub rotation: Quat,
}

/// Foxglove `Duration` (an entity's lifetime; zero = until replaced).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Lifetime {
    /// Seconds.
    pub sec: u64,
    /// Nanoseconds.
    pub nsec: u32,
}

/// Foxglove `CylinderPrimitive`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Cylinder {
    /// Pose of the centre; the axis is the pose's z.
    pub pose: Pose,
    /// Diameters in x, y and length in z.
    pub size: V3,
    /// Scale of the bottom face.
    pub bottom_scale: f64,
    /// Scale of the top face.
    pub top_scale: f64,
    /// Colour.
    pub color: Color,
}

/// Foxglove `LinePrimitive`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Line<'a> {
    /// 0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST.
    #[serde(rename = "type")]
    pub kind: u8,
    /// Pose of the points' frame.
    pub pose: Pose,
    /// Thickness (pixels when `scale_invariant`).
    pub thickness: f64,
    /// Thickness in pixels rather than metres.
    pub scale_invariant: bool,
    /// The points.
    pub points: &'a [V3],
    /// Colour.
    pub color: Color,
    /// Per-point colours (unused).
    pub colors: Empty,
    /// Indices (unused).
    pub indices: Empty,
}

/// Foxglove `TriangleListPrimitive`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Triangles<'a> {
    /// Pose of the points' frame.
    pub pose: Pose,
    /// Three points per triangle.
    pub points: &'a [V3],
    /// Colour.
    pub color: Color,
    /// Per-point colours (unused).
    pub colors: Empty,
    /// Indices (unused).
    pub indices: Empty,
}

/// Foxglove `SceneEntity` with the primitives Danaus uses.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SceneEntity<'a> {
    /// Time of the entity.
    pub timestamp: Time,
    /// Frame the entity is drawn in.
    pub frame_id: &'a str,
    /// Identifier (an entity replaces the previous one with the same id).
    pub id: &'a str,
    /// Lifetime.
    pub lifetime: Lifetime,
    /// Moves with its frame.
    pub frame_locked: bool,
    /// Metadata (unused).
    pub metadata: Empty,
    /// Arrows (unused).
    pub arrows: Empty,
    /// Cubes (unused).
    pub cubes: Empty,
    /// Spheres (unused).
    pub spheres: Empty,
    /// Cylinders.
    pub cylinders: &'a [Cylinder],
    /// Lines.
    pub lines: &'a [Line<'a>],
    /// Triangle lists.
    pub triangles: &'a [Triangles<'a>],
    /// Texts (unused).
    pub texts: Empty,
    /// Models (unused).
    pub models: Empty,
}

impl<'a> SceneEntity<'a> {
    /// An entity without primitives, to be filled in with struct update syntax.
    pub fn empty(timestamp: Time, frame_id: &'a str, id: &'a str, frame_locked: bool) -> Self {
        Self {
            timestamp,
            frame_id,
            id,
            lifetime: Lifetime { sec: 0, nsec: 0 },
            frame_locked,
            metadata: [],
            arrows: [],
            cubes: [],
            spheres: [],
            cylinders: &[],
            lines: &[],
            triangles: &[],
            texts: [],
            models: [],
        }
    }
}

/// `foxglove.SceneUpdate` without deletions.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SceneUpdate<'a> {
    /// Deletions (none).
    pub deletions: Empty,
    /// The entities added or replaced.
    pub entities: &'a [SceneEntity<'a>],
}

/// `danaus.Thorax`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Thorax {
    /// Time of the sample.
    pub timestamp: Time,
    /// Simulated time (s).
    pub t: f64,
    /// Position (m, NED).
    pub position: V3,
    /// Velocity (m/s, NED).
    pub velocity: V3,
    /// Acceleration (m/s^2, NED).
    pub acceleration: V3,
    /// 3-2-1 roll (deg).
    pub roll_deg: f64,
    /// 3-2-1 pitch (deg).
    pub pitch_deg: f64,
    /// 3-2-1 yaw (deg).
    pub yaw_deg: f64,
    /// Angular velocity (rad/s, F_B).
    pub angular_velocity: V3,
}

/// Wing Euler angles in degrees.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct AnglesDeg {
    /// Flapping angle (deg).
    pub phi_deg: f64,
    /// Deviation angle (deg).
    pub theta_deg: f64,
    /// Pitch angle (deg).
    pub psi_deg: f64,
}

impl From<&danaus_lie::WingAngles> for AnglesDeg {
    fn from(a: &danaus_lie::WingAngles) -> Self {
        Self {
            phi_deg: a.phi.to_degrees(),
            theta_deg: a.theta.to_degrees(),
            psi_deg: a.psi.to_degrees(),
        }
    }
}

/// `danaus.Wings`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Wings {
    /// Time of the sample.
    pub timestamp: Time,
    /// Simulated time (s).
    pub t: f64,
    /// Right wing.
    pub right: AnglesDeg,
    /// Left wing.
    pub left: AnglesDeg,
    /// Abdomen pitch relative to the thorax (deg).
    pub abdomen_pitch_deg: f64,
    /// On the downstroke.
    pub downstroke: bool,
}

/// `danaus.Loads`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Loads {
    /// Time of the sample.
    pub timestamp: Time,
    /// Simulated time (s).
    pub t: f64,
    /// Total aerodynamic force (N, F_I).
    pub aero_force: V3,
    /// Inertial coupling force (N, F_I).
    pub coupling_force: V3,
    /// Right-wing aerodynamic force (N, F_R).
    pub right_force: V3,
    /// Left-wing aerodynamic force (N, F_L).
    pub left_force: V3,
    /// Right-wing aerodynamic moment about the root (N m, F_R).
    pub right_moment: V3,
    /// Left-wing aerodynamic moment about the root (N m, F_L).
    pub left_moment: V3,
    /// Right-wing aerodynamic power (W).
    pub power_right: f64,
    /// Left-wing aerodynamic power (W).
    pub power_left: f64,
    /// Joint torque of the right wing, eq. (61) (N m, F_B).
    pub joint_torque_right: V3,
    /// Joint torque of the left wing (N m, F_B).
    pub joint_torque_left: V3,
    /// Joint torque of the abdomen (N m, F_B).
    pub joint_torque_abdomen: V3,
    /// Joint powers `[right, left, abdomen]` (W).
    pub joint_power: [f64; 3],
}
