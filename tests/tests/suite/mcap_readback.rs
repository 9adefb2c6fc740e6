//! Reads `trajectory.mcap` back with the `mcap` crate: channels, schemas, message counts,
//! and that the poses it carries are the simulated ones.

use std::collections::BTreeMap;

use danaus::output::mcap::{TOPICS, expected_counts};
use danaus::{Duration, Scenario, simulate};

fn short_run() -> (Scenario, danaus::Trajectory) {
    let mut s = Scenario::monarch_default();
    s.duration = Duration::Wingbeats(1.0);
    s.output.samples_per_wingbeat = 40;
    let t = simulate(&s).expect("the default scenario simulates");
    (s, t)
}

#[test]
fn mcap_has_foxglove_channels_schemas_and_counts() {
    let (s, traj) = short_run();
    let dir = tempfile::tempdir().unwrap();
    let written =
        danaus::output::write_run(dir.path(), &s.resolve().unwrap(), &traj, false, &mut |_| {})
            .unwrap();
    let path = dir.path().join("trajectory.mcap");
    assert!(written.contains(&path));
    let bytes = std::fs::read(&path).unwrap();

    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut schemas: BTreeMap<String, (String, String, String)> = BTreeMap::new();
    let mut first_thorax_tf = None;
    let mut last_time = 0u64;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert!(m.log_time >= last_time, "messages in time order");
        last_time = m.log_time;
        let topic = m.channel.topic.clone();
        *counts.entry(topic.clone()).or_default() += 1;
        let schema = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        schemas.insert(
            topic.clone(),
            (
                schema.name.clone(),
                schema.encoding.clone(),
                m.channel.message_encoding.clone(),
            ),
        );
        // Every schema is valid JSON with the name as title, every message valid JSON.
        let sj: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        assert_eq!(sj["title"], schema.name.as_str());
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        if topic == "/tf" && v["child_frame_id"] == "thorax" && first_thorax_tf.is_none() {
            first_thorax_tf = Some(v);
        }
    }
    let n = traj.samples.len();
    let expected = expected_counts(n);
    for t in TOPICS {
        assert_eq!(
            counts.get(*t).copied(),
            expected.get(t).copied(),
            "topic {t}"
        );
    }
    assert_eq!(counts.len(), TOPICS.len());
    assert_eq!(schemas["/tf"].0, "foxglove.FrameTransform");
    assert_eq!(schemas["/butterfly"].0, "foxglove.SceneUpdate");
    assert_eq!(schemas["/path"].0, "foxglove.SceneUpdate");
    for (enc, menc) in schemas.values().map(|(_, e, m)| (e, m)) {
        assert_eq!(enc, "jsonschema");
        assert_eq!(menc, "json");
    }
    // The first thorax transform is the initial position with the thorax pitch rotation.
    let tf = first_thorax_tf.unwrap();
    let s0 = &traj.samples[0];
    assert_eq!(tf["parent_frame_id"], "ned");
    for (i, k) in ["x", "y", "z"].iter().enumerate() {
        assert!((tf["translation"][k].as_f64().unwrap() - s0.position[i]).abs() < 1e-12);
    }
    let q = &tf["rotation"];
    let (qx, qy, qz, qw) = (
        q["x"].as_f64().unwrap(),
        q["y"].as_f64().unwrap(),
        q["z"].as_f64().unwrap(),
        q["w"].as_f64().unwrap(),
    );
    assert!((qx * qx + qy * qy + qz * qz + qw * qw - 1.0).abs() < 1e-12);
    // A pure pitch: rotation about +e2 by theta_B with cos(theta_B) = R11.
    assert!(qx.abs() < 1e-12 && qz.abs() < 1e-12);
    let theta = 2.0 * qy.atan2(qw);
    assert!((theta.cos() - s0.attitude[(0, 0)]).abs() < 1e-12);
    assert!((theta.sin() - s0.attitude[(0, 2)]).abs() < 1e-12);
}

#[test]
fn scene_has_cylinders_and_wing_meshes() {
    let (s, traj) = short_run();
    let insect = s.resolve().unwrap().insect;
    let bytes =
        danaus::output::mcap::encode(&traj, &insect, std::path::Path::new("x.mcap")).unwrap();
    let m = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .find(|m| m.channel.topic == "/butterfly")
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
    let entities = v["entities"].as_array().unwrap();
    let ids: Vec<&str> = entities.iter().map(|e| e["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["thorax", "abdomen", "right_wing", "left_wing"]);
    assert_eq!(entities[0]["cylinders"].as_array().unwrap().len(), 1);
    let h = entities[0]["cylinders"][0]["size"]["z"].as_f64().unwrap();
    assert!((h - insect.thorax_length()).abs() < 1e-15);
    // The wing mesh is whole triangles covering the planform area.
    let pts = entities[2]["triangles"][0]["points"].as_array().unwrap();
    assert_eq!(pts.len() % 3, 0);
    let p = |k: usize| {
        let q = &pts[k];
        [q["x"].as_f64().unwrap(), q["y"].as_f64().unwrap()]
    };
    let mut area = 0.0;
    for k in (0..pts.len()).step_by(3) {
        let (a, b, c) = (p(k), p(k + 1), p(k + 2));
        area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs();
    }
    let s_exact = insect.wing().area();
    assert!(
        (area - s_exact).abs() / s_exact < 0.02,
        "mesh area {area} vs S {s_exact}"
    );
    // The left wing is the mirror: its points have y <= 0.
    let left = entities[3]["triangles"][0]["points"].as_array().unwrap();
    assert!(left.iter().all(|q| q["y"].as_f64().unwrap() <= 0.0));
}
