use super::*;
use serde_json::Value;

fn scenario_and_insect() -> (crate::Scenario, Insect) {
    let mut s = crate::Scenario::monarch_default();
    s.duration = crate::Duration::Wingbeats(1.0);
    let insect = s.resolve().unwrap().insect;
    (s, insect)
}

/// `n` samples: one simulated wingbeat repeated, each repetition a period later and
/// displaced by the wingbeat's own displacement (a steady flight of any length without
/// integrating it).
fn samples(n: usize) -> Vec<Sample> {
    let (s, _) = scenario_and_insect();
    let t = crate::simulate(&s).unwrap();
    let base = &t.samples[..t.samples.len() - 1];
    let period = t.samples.last().unwrap().t - base[0].t;
    let shift = t.samples.last().unwrap().position - base[0].position;
    (0..n)
        .map(|k| {
            let (rep, i) = (k / base.len(), k % base.len());
            let mut x = base[i];
            x.t += rep as f64 * period;
            x.position += rep as f64 * shift;
            x
        })
        .collect()
}

fn encode_samples(samples: &[Sample], insect: &Insect) -> Vec<u8> {
    let mut m = McapStream::new(Cursor::new(Vec::new()), insect, Path::new("t.mcap")).unwrap();
    for s in samples {
        m.push(s).unwrap();
    }
    m.finish().unwrap().into_inner()
}

#[test]
fn the_file_grows_linearly_with_the_number_of_samples() {
    let (_, insect) = scenario_and_insect();
    let all = samples(16_000);
    let small = encode_samples(&all[..2_000], &insect).len() as f64 / 2_000.0;
    let large = encode_samples(&all, &insect).len() as f64 / 16_000.0;
    // Bytes per sample at 2k and 16k samples agree to 3 %: the fixed header, schemas and
    // summary are a few kB, well under 3 % of 2k samples x ~1 kB; a path re-sent whole
    // (the old writer) made the 16k file 6x bigger per sample.
    assert!(
        (large / small - 1.0).abs() < 0.03,
        "{small:.1} vs {large:.1} bytes per sample"
    );
}

#[test]
fn scene_counts_match_expected_counts_for_every_length() {
    let (_, insect) = scenario_and_insect();
    let all = samples(215);
    for n in [0, 1, 2, 9, 10, 11, 20, 21, 25, 100, 101, 102, 215] {
        let bytes = encode_samples(&all[..n], &insect);
        let mut counts: BTreeMap<String, usize> = BTreeMap::new();
        for m in mcap::MessageStream::new(&bytes).unwrap() {
            *counts.entry(m.unwrap().channel.topic.clone()).or_default() += 1;
        }
        for (topic, c) in expected_counts(n) {
            assert_eq!(
                counts.get(topic).copied().unwrap_or(0),
                c,
                "n = {n}, {topic}"
            );
        }
    }
}

#[test]
fn the_path_segments_join_into_the_whole_flown_path() {
    let (_, insect) = scenario_and_insect();
    let all = samples(137);
    let bytes = encode_samples(&all, &insect);
    let mut joined: Vec<[f64; 3]> = Vec::new();
    let mut ids = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic != "/path" {
            continue;
        }
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        let e = &v["entities"][0];
        ids.push(e["id"].as_str().unwrap().to_string());
        let pts = e["lines"][0]["points"].as_array().unwrap();
        assert!(pts.len() <= SCENE_EVERY + 1, "bounded segments");
        let pts: Vec<[f64; 3]> = pts
            .iter()
            .map(|p| ["x", "y", "z"].map(|k| p[k].as_f64().unwrap()))
            .collect();
        // Each segment starts where the previous one ended.
        let skip = usize::from(!joined.is_empty());
        if skip == 1 {
            assert_eq!(joined.last(), pts.first());
        }
        joined.extend_from_slice(&pts[skip..]);
    }
    assert_eq!(joined.len(), all.len());
    for (p, s) in joined.iter().zip(&all) {
        for (&a, &b) in p.iter().zip(s.position.iter()) {
            // serde_json writes the shortest round-trip text but its default parser is
            // correct only to about one ulp.
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * b.abs(),
                "t = {}: {a} vs {b}",
                s.t
            );
        }
    }
    let mut unique = ids.clone();
    unique.dedup();
    assert_eq!(unique.len(), ids.len(), "every segment has its own id");
}

/// Checks `v` against the JSON Schema subset Danaus uses (`type`, `properties`, `items`):
/// every field of the message is declared with its type.
fn conforms(v: &Value, schema: &Value, at: &str) {
    if let Some(t) = schema["type"].as_str() {
        let ok = match t {
            "object" => v.is_object(),
            "array" => v.is_array(),
            "number" => v.is_number(),
            "integer" => v.is_u64() || v.is_i64(),
            "string" => v.is_string(),
            "boolean" => v.is_boolean(),
            _ => false,
        };
        assert!(ok, "{at}: {v} is not {t}");
    }
    if let (Some(obj), Some(props)) = (v.as_object(), schema["properties"].as_object()) {
        for (k, x) in obj {
            let s = props
                .get(k)
                .unwrap_or_else(|| panic!("{at}.{k} is not in the schema"));
            conforms(x, s, &format!("{at}.{k}"));
        }
    }
    if let (Some(arr), Some(items)) = (v.as_array(), schema.get("items")) {
        for (i, x) in arr.iter().enumerate() {
            conforms(x, items, &format!("{at}[{i}]"));
        }
    }
}

#[test]
fn every_message_conforms_to_its_channel_schema() {
    let (_, insect) = scenario_and_insect();
    let bytes = encode_samples(&samples(12), &insect);
    let mut topics = std::collections::BTreeSet::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let schema: Value =
            serde_json::from_slice(&m.channel.schema.as_ref().unwrap().data).unwrap();
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        conforms(&v, &schema, &m.channel.topic);
        topics.insert(m.channel.topic.clone());
    }
    assert_eq!(topics.len(), TOPICS.len());
}

#[test]
fn samples_going_back_in_time_are_an_error_naming_the_file() {
    let (_, insect) = scenario_and_insect();
    let all = samples(3);
    let mut m = McapStream::new(Cursor::new(Vec::new()), &insect, Path::new("t.mcap")).unwrap();
    m.push(&all[1]).unwrap();
    let e = m.push(&all[0]).unwrap_err();
    assert!(e.to_string().contains("t.mcap"), "{e}");
    let mut nan = all[2];
    nan.t = f64::NAN;
    assert!(m.push(&nan).is_err());
}
