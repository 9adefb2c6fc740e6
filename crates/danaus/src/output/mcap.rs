//! `trajectory.mcap`: the run as an MCAP file that Foxglove replays without set-up.
//!
//! Written with the `mcap` crate, JSON message encoding and the JSON schemas of Foxglove's
//! published message types (by name, so Foxglove's panels recognise them):
//!
//! | topic | schema | per sample | content |
//! |---|---|---|---|
//! | `/tf` | `foxglove.FrameTransform` | 5 | `world -> ned -> thorax -> {right_wing, left_wing, abdomen}` |
//! | `/butterfly` | `foxglove.SceneUpdate` | every [`SCENE_EVERY`]th | thorax and abdomen cylinders, wings as planform triangle meshes and outlines, frame-locked |
//! | `/path` | `foxglove.SceneUpdate` | every [`SCENE_EVERY`]th | the flown path so far as a line strip in `ned` |
//! | `/thorax` | `danaus.Thorax` (JSON) | 1 | position, velocity, acceleration, Euler angles |
//! | `/wings` | `danaus.Wings` (JSON) | 1 | wing angles (deg), abdomen pitch, downstroke flag |
//! | `/loads` | `danaus.Loads` (JSON) | 1 | aerodynamic and coupling forces, root moments, aerodynamic power, joint torques (61) and joint power |
//!
//! `world` is z-up (north-west-up, as Foxglove's 3D panel expects); `ned` is the paper's
//! F_I, turned half a turn about north.

use std::collections::BTreeMap;
use std::io::{Cursor, Write};
use std::path::Path;

use danaus_lie::{Mat3, Vec3};
use danaus_morphology::Insect;
use nalgebra::{Rotation3, UnitQuaternion};
use serde_json::{Value, json};

use crate::error::{Error, Result};
use crate::output::atomic::write_bytes_atomic;
use crate::simulate::Trajectory;

/// A scene update is written every this many samples (and at the first and last).
pub const SCENE_EVERY: usize = 10;

/// The topics written, in order of creation.
pub const TOPICS: &[&str] = &["/tf", "/butterfly", "/path", "/thorax", "/wings", "/loads"];

fn time(t_ns: u64) -> Value {
    json!({ "sec": t_ns / 1_000_000_000, "nsec": t_ns % 1_000_000_000 })
}

fn vec3(v: &Vec3) -> Value {
    json!({ "x": v.x, "y": v.y, "z": v.z })
}

fn quaternion(r: &Mat3) -> Value {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    json!({ "x": q.i, "y": q.j, "z": q.k, "w": q.w })
}

fn pose(position: Vec3, r: &Mat3) -> Value {
    json!({ "position": vec3(&position), "orientation": quaternion(r) })
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({ "r": r, "g": g, "b": b, "a": a })
}

fn transform(t_ns: u64, parent: &str, child: &str, translation: Vec3, r: &Mat3) -> Value {
    json!({
        "timestamp": time(t_ns),
        "parent_frame_id": parent,
        "child_frame_id": child,
        "translation": vec3(&translation),
        "rotation": quaternion(r),
    })
}

/// JSON Schema of Foxglove's `Time` (`sec`, `nsec`).
fn time_schema() -> Value {
    json!({
        "type": "object",
        "properties": { "sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999} }
    })
}

fn vector3_schema() -> Value {
    json!({ "type": "object", "properties": { "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"} } })
}

fn quaternion_schema() -> Value {
    json!({ "type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"} } })
}

fn pose_schema() -> Value {
    json!({ "type": "object", "properties": { "position": vector3_schema(), "orientation": quaternion_schema() } })
}

fn color_schema() -> Value {
    json!({ "type": "object", "properties": {
        "r": {"type": "number"}, "g": {"type": "number"}, "b": {"type": "number"}, "a": {"type": "number"} } })
}

/// JSON Schema of `foxglove.FrameTransform`.
pub fn frame_transform_schema() -> Value {
    json!({
        "title": "foxglove.FrameTransform",
        "description": "A transform between two reference frames in 3D space",
        "$comment": "Field names and types of Foxglove's published foxglove.FrameTransform schema",
        "type": "object",
        "properties": {
            "timestamp": time_schema(),
            "parent_frame_id": {"type": "string"},
            "child_frame_id": {"type": "string"},
            "translation": vector3_schema(),
            "rotation": quaternion_schema(),
        }
    })
}

/// JSON Schema of `foxglove.SceneUpdate` (the primitives Danaus uses: cylinders, lines,
/// triangle lists; the other primitive arrays are accepted empty).
pub fn scene_update_schema() -> Value {
    let point_list = json!({"type": "array", "items": vector3_schema()});
    let color_list = json!({"type": "array", "items": color_schema()});
    let cylinder = json!({ "type": "object", "properties": {
        "pose": pose_schema(), "size": vector3_schema(),
        "bottom_scale": {"type": "number"}, "top_scale": {"type": "number"}, "color": color_schema() } });
    let line = json!({ "type": "object", "properties": {
        "type": {"type": "integer", "description": "0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"},
        "pose": pose_schema(), "thickness": {"type": "number"}, "scale_invariant": {"type": "boolean"},
        "points": point_list, "color": color_schema(), "colors": color_list,
        "indices": {"type": "array", "items": {"type": "integer"}} } });
    let triangles = json!({ "type": "object", "properties": {
        "pose": pose_schema(), "points": point_list, "color": color_schema(), "colors": color_list,
        "indices": {"type": "array", "items": {"type": "integer"}} } });
    let any_list = json!({"type": "array", "items": {"type": "object"}});
    let entity = json!({ "type": "object", "properties": {
        "timestamp": time_schema(), "frame_id": {"type": "string"}, "id": {"type": "string"},
        "lifetime": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
        "frame_locked": {"type": "boolean"},
        "metadata": {"type": "array", "items": {"type": "object", "properties": {"key": {"type": "string"}, "value": {"type": "string"}}}},
        "arrows": any_list, "cubes": any_list, "spheres": any_list,
        "cylinders": {"type": "array", "items": cylinder},
        "lines": {"type": "array", "items": line},
        "triangles": {"type": "array", "items": triangles},
        "texts": any_list, "models": any_list } });
    json!({
        "title": "foxglove.SceneUpdate",
        "description": "An update to the entities displayed in a 3D scene",
        "$comment": "Field names and types of Foxglove's published foxglove.SceneUpdate schema",
        "type": "object",
        "properties": {
            "deletions": {"type": "array", "items": {"type": "object", "properties": {
                "timestamp": time_schema(), "type": {"type": "integer"}, "id": {"type": "string"} }}},
            "entities": {"type": "array", "items": entity},
        }
    })
}

fn object_schema(title: &str, fields: &[(&str, Value)]) -> Value {
    let props: serde_json::Map<String, Value> = fields
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect();
    json!({ "title": title, "type": "object", "properties": props })
}

fn number() -> Value {
    json!({"type": "number"})
}

fn angles_schema() -> Value {
    json!({ "type": "object", "properties": { "phi_deg": number(), "theta_deg": number(), "psi_deg": number() } })
}

/// The wing planform as a triangle list and a closed outline in the wing frame, `side`
/// sign `+1` (right, `y` toward the tip) or `-1` (left).
fn wing_geometry(insect: &Insect, sign: f64) -> (Vec<Value>, Vec<Value>) {
    let w = insect.wing();
    let n = 24;
    let ys: Vec<f64> = (0..=n).map(|k| w.span() * k as f64 / n as f64).collect();
    let le: Vec<Vec3> = ys
        .iter()
        .map(|&y| Vec3::new(w.leading_edge(y), sign * y, 0.0))
        .collect();
    let te: Vec<Vec3> = ys
        .iter()
        .map(|&y| Vec3::new(w.trailing_edge(y), sign * y, 0.0))
        .collect();
    let mut tris = Vec::new();
    for k in 0..n {
        for p in [le[k], te[k], le[k + 1], te[k], te[k + 1], le[k + 1]] {
            tris.push(vec3(&p));
        }
    }
    let outline: Vec<Value> = le.iter().chain(te.iter().rev()).map(vec3).collect();
    (tris, outline)
}

fn scene(insect: &Insect, t_ns: u64) -> Value {
    let y90 = danaus_lie::so3::exp_axis(1, std::f64::consts::FRAC_PI_2);
    let identity = Mat3::identity();
    let stamp = time(t_ns);
    let cyl = |len: f64, dia: f64, centre: Vec3, c: Value| {
        json!({ "pose": pose(centre, &y90), "size": {"x": dia, "y": dia, "z": len},
                "bottom_scale": 1.0, "top_scale": 1.0, "color": c })
    };
    let entity = |frame: &str,
                  id: &str,
                  cylinders: Vec<Value>,
                  lines: Vec<Value>,
                  triangles: Vec<Value>| {
        json!({ "timestamp": stamp, "frame_id": frame, "id": id, "lifetime": {"sec": 0, "nsec": 0},
                "frame_locked": true, "metadata": [], "arrows": [], "cubes": [], "spheres": [],
                "cylinders": cylinders, "lines": lines, "triangles": triangles, "texts": [], "models": [] })
    };
    let thorax = entity(
        "thorax",
        "thorax",
        vec![cyl(
            insect.thorax_length(),
            insect.thorax_width(),
            Vec3::zeros(),
            color(0.15, 0.1, 0.05, 1.0),
        )],
        vec![],
        vec![],
    );
    let abdomen = entity(
        "abdomen",
        "abdomen",
        vec![cyl(
            insect.abdomen_length(),
            insect.abdomen_width(),
            Vec3::new(-insect.abdomen_length() / 2.0, 0.0, 0.0),
            color(0.2, 0.12, 0.05, 1.0),
        )],
        vec![],
        vec![],
    );
    let mut wings = Vec::new();
    for (frame, sign) in [("right_wing", 1.0), ("left_wing", -1.0)] {
        let (tris, outline) = wing_geometry(insect, sign);
        let line = json!({ "type": 1, "pose": pose(Vec3::zeros(), &identity), "thickness": 1.5,
            "scale_invariant": true, "points": outline, "color": color(0.05, 0.05, 0.05, 1.0),
            "colors": [], "indices": [] });
        let mesh = json!({ "pose": pose(Vec3::zeros(), &identity), "points": tris,
            "color": color(0.95, 0.5, 0.05, 0.85), "colors": [], "indices": [] });
        wings.push(entity(frame, frame, vec![], vec![line], vec![mesh]));
    }
    json!({ "deletions": [], "entities": [thorax, abdomen, wings[0].clone(), wings[1].clone()] })
}

fn path_scene(points: &[Vec3], t_ns: u64) -> Value {
    let identity = Mat3::identity();
    let pts: Vec<Value> = points.iter().map(vec3).collect();
    json!({ "deletions": [], "entities": [{
        "timestamp": time(t_ns), "frame_id": "ned", "id": "path", "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": false, "metadata": [], "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
        "lines": [{ "type": 0, "pose": pose(Vec3::zeros(), &identity), "thickness": 2.0, "scale_invariant": true,
                    "points": pts, "color": color(0.1, 0.3, 0.9, 1.0), "colors": [], "indices": [] }],
        "triangles": [], "texts": [], "models": [] }] })
}

/// Message counts per topic for a trajectory of `n` samples (for tests and the summary).
pub fn expected_counts(n: usize) -> BTreeMap<&'static str, usize> {
    let scenes = scene_sample_indices(n).len();
    BTreeMap::from([
        ("/tf", 5 * n),
        ("/butterfly", scenes),
        ("/path", scenes),
        ("/thorax", n),
        ("/wings", n),
        ("/loads", n),
    ])
}

fn scene_sample_indices(n: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).step_by(SCENE_EVERY).collect();
    if n > 0 && v.last() != Some(&(n - 1)) {
        v.push(n - 1);
    }
    v
}

/// Encodes `trajectory` of `insect` as MCAP bytes.
pub fn encode(trajectory: &Trajectory, insect: &Insect, path: &Path) -> Result<Vec<u8>> {
    let err = |e: mcap::McapError| Error::Mcap {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut writer = mcap::WriteOptions::new()
        .profile("")
        .library(concat!("danaus ", env!("CARGO_PKG_VERSION")))
        .create(Cursor::new(Vec::new()))
        .map_err(err)?;
    let no_meta = BTreeMap::new();
    let mut add = |name: &str, schema: &Value, topic: &str| -> Result<u16> {
        let bytes = serde_json::to_vec(schema).expect("schema serialises");
        let sid = writer.add_schema(name, "jsonschema", &bytes).map_err(err)?;
        writer
            .add_channel(sid, topic, "json", &no_meta)
            .map_err(err)
    };
    let tf = add("foxglove.FrameTransform", &frame_transform_schema(), "/tf")?;
    let scene_schema = scene_update_schema();
    let butterfly = add("foxglove.SceneUpdate", &scene_schema, "/butterfly")?;
    let path_ch = add("foxglove.SceneUpdate", &scene_schema, "/path")?;
    let thorax_ch = add(
        "danaus.Thorax",
        &object_schema(
            "danaus.Thorax",
            &[
                ("timestamp", time_schema()),
                ("t", number()),
                ("position", vector3_schema()),
                ("velocity", vector3_schema()),
                ("acceleration", vector3_schema()),
                ("roll_deg", number()),
                ("pitch_deg", number()),
                ("yaw_deg", number()),
                ("angular_velocity", vector3_schema()),
            ],
        ),
        "/thorax",
    )?;
    let wings_ch = add(
        "danaus.Wings",
        &object_schema(
            "danaus.Wings",
            &[
                ("timestamp", time_schema()),
                ("t", number()),
                ("right", angles_schema()),
                ("left", angles_schema()),
                ("abdomen_pitch_deg", number()),
                ("downstroke", json!({"type": "boolean"})),
            ],
        ),
        "/wings",
    )?;
    let loads_ch = add(
        "danaus.Loads",
        &object_schema(
            "danaus.Loads",
            &[
                ("timestamp", time_schema()),
                ("t", number()),
                ("aero_force", vector3_schema()),
                ("coupling_force", vector3_schema()),
                ("right_force", vector3_schema()),
                ("left_force", vector3_schema()),
                ("right_moment", vector3_schema()),
                ("left_moment", vector3_schema()),
                ("power_right", number()),
                ("power_left", number()),
                ("joint_torque_right", vector3_schema()),
                ("joint_torque_left", vector3_schema()),
                ("joint_torque_abdomen", vector3_schema()),
                ("joint_power", json!({"type": "array", "items": number()})),
            ],
        ),
        "/loads",
    )?;

    let mass = insect.mass_model();
    let ned = Mat3::from_diagonal(&Vec3::new(1.0, -1.0, -1.0));
    let t_origin = trajectory
        .samples
        .first()
        .map(|s| s.t.min(0.0))
        .unwrap_or(0.0);
    let mut sequence = 0u32;
    let mut write =
        |w: &mut mcap::Writer<Cursor<Vec<u8>>>, channel: u16, t_ns: u64, v: &Value| -> Result<()> {
            sequence += 1;
            let data = serde_json::to_vec(v).expect("message serialises");
            w.write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id: channel,
                    sequence,
                    log_time: t_ns,
                    publish_time: t_ns,
                },
                &data,
            )
            .map_err(err)
        };
    let scenes = scene_sample_indices(trajectory.samples.len());
    let deg = f64::to_degrees;
    let mut path_points = Vec::new();
    for (k, s) in trajectory.samples.iter().enumerate() {
        let t_ns = ((s.t - t_origin) * 1e9).round().max(0.0) as u64;
        let stamp = time(t_ns);
        for m in [
            transform(t_ns, "world", "ned", Vec3::zeros(), &ned),
            transform(t_ns, "ned", "thorax", s.position, &s.attitude),
            transform(
                t_ns,
                "thorax",
                "right_wing",
                mass.right_wing.joint,
                &s.right_wing_attitude,
            ),
            transform(
                t_ns,
                "thorax",
                "left_wing",
                mass.left_wing.joint,
                &s.left_wing_attitude,
            ),
            transform(
                t_ns,
                "thorax",
                "abdomen",
                mass.abdomen.joint,
                &s.abdomen_attitude,
            ),
        ] {
            write(&mut writer, tf, t_ns, &m)?;
        }
        path_points.push(s.position);
        if scenes.binary_search(&k).is_ok() {
            write(&mut writer, butterfly, t_ns, &scene(insect, t_ns))?;
            write(&mut writer, path_ch, t_ns, &path_scene(&path_points, t_ns))?;
        }
        let [roll, pitch, yaw] = s.euler_angles();
        write(
            &mut writer,
            thorax_ch,
            t_ns,
            &json!({ "timestamp": stamp, "t": s.t, "position": vec3(&s.position), "velocity": vec3(&s.velocity),
                     "acceleration": vec3(&s.acceleration), "roll_deg": deg(roll), "pitch_deg": deg(pitch),
                     "yaw_deg": deg(yaw), "angular_velocity": vec3(&s.angular_velocity) }),
        )?;
        let angles = |a: &danaus_lie::WingAngles| json!({ "phi_deg": deg(a.phi), "theta_deg": deg(a.theta), "psi_deg": deg(a.psi) });
        write(
            &mut writer,
            wings_ch,
            t_ns,
            &json!({ "timestamp": stamp, "t": s.t, "right": angles(&s.right_wing), "left": angles(&s.left_wing),
                     "abdomen_pitch_deg": deg(s.abdomen_pitch), "downstroke": s.is_downstroke() }),
        )?;
        write(
            &mut writer,
            loads_ch,
            t_ns,
            &json!({ "timestamp": stamp, "t": s.t, "aero_force": vec3(&s.aero_force),
                     "coupling_force": vec3(&s.coupling_force), "right_force": vec3(&s.right_load.force),
                     "left_force": vec3(&s.left_load.force), "right_moment": vec3(&s.right_load.moment),
                     "left_moment": vec3(&s.left_load.moment), "power_right": s.right_aero_power,
                     "power_left": s.left_aero_power,
                     "joint_torque_right": vec3(&s.joint_torques[0]), "joint_torque_left": vec3(&s.joint_torques[1]),
                     "joint_torque_abdomen": vec3(&s.joint_torques[2]), "joint_power": s.joint_power.to_vec() }),
        )?;
    }
    writer.finish().map_err(err)?;
    let mut bytes = writer.into_inner().into_inner();
    bytes.flush().ok();
    Ok(bytes)
}

/// Writes `trajectory.mcap` atomically.
pub fn write_mcap(path: &Path, trajectory: &Trajectory, insect: &Insect) -> Result<()> {
    let bytes = encode(trajectory, insect, path)?;
    write_bytes_atomic(path, &bytes)
}
