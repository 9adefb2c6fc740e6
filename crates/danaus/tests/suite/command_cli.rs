//! `danaus fly --command FILE`: the command profile's file format (every bad input a
//! one-line error naming the file and the key), the shipped Monarch profiles, and a short
//! profile flown end to end into `command.json` and `command.csv`.

use danaus::control::CommandProfile;
use danaus_control::Leg;

use super::control_cli::{danaus, json};

/// A valid profile: a 2 x 1 family, one segment.
const GOOD: &str = r#"
[family]
forward_speeds = [1.5, 1.8]
climb_rates = [0.0]

[[segment]]
wingbeats = 3
velocity = [1.6, 0.0, 0.0]
"#;

/// The error text of parsing `text` as `bad.toml`.
fn error_of(text: &str) -> String {
    CommandProfile::parse(text, "bad.toml")
        .unwrap_err()
        .to_string()
}

/// Each bad input is one line naming the file and the key.
#[test]
fn bad_command_files_are_one_line_errors_naming_the_file_and_key() {
    assert!(CommandProfile::parse(GOOD, "good.toml").is_ok());
    let cases = [
        (
            GOOD.replace("wingbeats = 3", "wingbeats = 3\nwingbeat = 2"),
            "wingbeat",
        ),
        (
            GOOD.replace("wingbeats = 3", "wingbeats = -3"),
            "segment[0].wingbeats",
        ),
        (
            GOOD.replace("wingbeats = 3", "wingbeats = 2.5"),
            "segment[0].wingbeats",
        ),
        (
            GOOD.split("[[segment]]").next().unwrap().to_string(),
            "the profile is empty",
        ),
        (
            GOOD.replace("[1.6, 0.0, 0.0]", "[12.0, 0.0, 0.0]"),
            "segment[0].velocity",
        ),
        (
            GOOD.replace("[1.6, 0.0, 0.0]", "[nan, 0.0, 0.0]"),
            "segment[0].velocity",
        ),
        (GOOD.replace("[1.5, 1.8]", "[1.8, 1.5]"), "family"),
        (GOOD.replace("[family]", "[familly]"), "familly"),
        (
            format!(
                "{GOOD}\n[[waypoint]]\nposition = [1.0, 0.0, inf]\nspeed = 1.0\nreach_radius = 0.2\nmax_wingbeats = 10\n"
            ),
            "waypoint[0].position",
        ),
        (
            format!(
                "{GOOD}\n[[waypoint]]\nposition = [1.0, 0.0, 0.0]\nspeed = 1.0\nreach_radius = -0.2\nmax_wingbeats = 10\n"
            ),
            "waypoint[0].reach_radius",
        ),
        (
            GOOD.replace(
                "velocity = [1.6, 0.0, 0.0]",
                "velocity = [1.6, 0.0, 0.0]\nspeed = 1.0",
            ),
            "segment[0].velocity",
        ),
        (
            GOOD.replace("[family]", "[outer]\nposition_gain = 0.0\n[family]"),
            "position_gain",
        ),
        // More trims than a family holds (9 x 9 > 64), and legs longer than one flight.
        (
            GOOD.replace(
                "[1.5, 1.8]",
                "[1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8]",
            )
            .replace(
                "climb_rates = [0.0]",
                "climb_rates = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]",
            ),
            "81 grid points",
        ),
        (
            format!("{GOOD}\n[[segment]]\nvelocity = [1.6, 0.0, 0.0]\nwingbeats = 100000\n"),
            "the legs add up to 100003 wingbeats",
        ),
        // A turn: its rate finite and within +-573 deg/s, with speed (and climb) only,
        // named by its segment; the family's turn rates in deg/s, increasing.
        (
            format!("{GOOD}\n[[segment]]\nwingbeats = 5\nspeed = 1.6\nturn_rate_deg_s = nan\n"),
            "segment[1].turn_rate_deg_s: NaN is not a number",
        ),
        (
            format!("{GOOD}\n[[segment]]\nwingbeats = 5\nspeed = 1.6\nturn_rate_deg_s = 1000.0\n"),
            "segment[1].turn_rate_deg_s: 1000 is not a number within +-573 deg/s",
        ),
        (
            format!(
                "{GOOD}\n[[segment]]\nwingbeats = 5\nspeed = 1.6\nheading_deg = 30.0\nturn_rate_deg_s = 20.0\n"
            ),
            "segment[1].turn_rate_deg_s: a turn starts on the heading reached",
        ),
        (
            GOOD.replace(
                "[[segment]]\nwingbeats = 3\nvelocity = [1.6, 0.0, 0.0]",
                "[[segment]]\nwingbeats = 3\nvelocity = [1.6, 0.0, 0.0]\nturn_rate_deg_s = 20.0",
            ),
            "segment[0].turn_rate_deg_s",
        ),
        (
            GOOD.replace(
                "climb_rates = [0.0]",
                "climb_rates = [0.0]\nturn_rates_deg_s = [20.0, 0.0]",
            ),
            "family.turn_rates_deg_s[1]: 0 deg/s",
        ),
    ];
    for (text, key) in cases {
        let e = error_of(&text);
        eprintln!("{e}");
        assert!(e.contains("command bad.toml"), "{e}");
        assert!(e.contains(key), "{key}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
}

/// The shipped profiles parse; the climb ends in a coordinated turn at 10 deg/s on the
/// family's turn-rate grid, and the transition's segments lie inside its family's grid.
#[test]
fn the_shipped_monarch_profiles_parse() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/commands");
    let climb = CommandProfile::load(&dir.join("monarch_climb.toml")).unwrap();
    assert_eq!(climb.legs.len(), 3);
    let Leg::Turn {
        turn_rate,
        climb: c,
        ..
    } = climb.legs[2]
    else {
        panic!()
    };
    assert!((turn_rate.to_degrees() - 10.0).abs() < 1e-12);
    assert!((c - 0.38).abs() < 1e-15);
    assert_eq!(climb.turn_rates, vec![0.0, 10f64.to_radians()]);
    let t = CommandProfile::load(&dir.join("monarch_accelerate.toml")).unwrap();
    for l in &t.legs {
        if let Leg::Velocity { velocity, .. } = l {
            assert!(
                velocity[0] >= t.forward_speeds[0]
                    && velocity[0] <= *t.forward_speeds.last().unwrap()
            );
        }
    }
    let e = CommandProfile::load(&dir.join("missing.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.toml"), "{e}");
}

/// A short profile flown by the binary: a level segment then a waypoint 2 m ahead,
/// `command.json` with one summary per leg, the waypoint reached within its 0.2 m,
/// and `command.csv` with one row per wingbeat flown.
#[test]
fn fly_command_writes_the_tracking_per_leg_and_per_wingbeat() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("short.toml");
    std::fs::write(
        &file,
        format!(
            "{GOOD}\n[[waypoint]]\nposition = [2.5, 0.0, 0.0]\nspeed = 1.6\nreach_radius = 0.2\nmax_wingbeats = 30\n"
        ),
    )
    .unwrap();
    let out = dir.path().join("run");
    let o = danaus(
        &["fly", "--command", file.to_str().unwrap(), "-q"],
        Some(&out),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = json(&out.join("command.json"));
    let legs = j["legs"].as_array().unwrap();
    assert_eq!(legs.len(), 2);
    assert_eq!(legs[1]["reached"], true, "{j}");
    assert!(legs[1]["final_position_error"].as_f64().unwrap() <= 0.2);
    assert_eq!(j["family"].as_array().unwrap().len(), 2);
    let csv = std::fs::read_to_string(out.join("command.csv")).unwrap();
    assert_eq!(
        csv.lines().count() - 1,
        j["wingbeats_flown"].as_u64().unwrap() as usize
    );
    assert!(csv.starts_with("wingbeat_count,leg_count,t_s,x_m"));
    // --command is a flight of its own: with --monte-carlo it is refused by the parser.
    let o = danaus(
        &[
            "fly",
            "--command",
            file.to_str().unwrap(),
            "--monte-carlo",
            "4",
        ],
        None,
    );
    assert!(!o.status.success());
}
