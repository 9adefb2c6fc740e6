//! The JSON Schemas of the MCAP channels: Foxglove's published `FrameTransform` and
//! `SceneUpdate` (field names and types as Foxglove publishes them, so its panels
//! recognise the messages) and Danaus's own `danaus.Thorax`, `danaus.Wings`,
//! `danaus.Loads`. Each is serialised once per file, so `serde_json::Value` is fine here.

use serde_json::{Value, json};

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

/// JSON Schema of `danaus.Thorax` (the `/thorax` messages).
pub fn thorax_schema() -> Value {
    object_schema(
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
    )
}

/// JSON Schema of `danaus.Wings` (the `/wings` messages).
pub fn wings_schema() -> Value {
    object_schema(
        "danaus.Wings",
        &[
            ("timestamp", time_schema()),
            ("t", number()),
            ("right", angles_schema()),
            ("left", angles_schema()),
            ("abdomen_pitch_deg", number()),
            ("downstroke", json!({"type": "boolean"})),
        ],
    )
}

/// JSON Schema of `danaus.Loads` (the `/loads` messages).
pub fn loads_schema() -> Value {
    object_schema(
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
    )
}
