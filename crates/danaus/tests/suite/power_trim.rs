//! `danaus trim --cost power`: the minimum-power trim of (63) with the frequency free
//! needs no more power than `--cost change` of the same spec, within the residual
//! tolerance, and `trim.json` says which cost and how much power.

use std::path::Path;
use std::process::Command;

fn trim(cost: &str, out: &Path) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_danaus"))
        .args([
            "-q",
            "trim",
            "--model",
            "position",
            "--free",
            "stroke_amplitude,mean_stroke,pitch_offset,frequency",
            "--cost",
            cost,
            "--out",
        ])
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("trim.json")).unwrap()).unwrap()
}

#[test]
fn trim_cost_power_needs_no_more_power_than_cost_change() {
    let dir = tempfile::tempdir().unwrap();
    let change = trim("change", &dir.path().join("change"));
    let power = trim("power", &dir.path().join("power"));
    assert_eq!(change["cost"], "change");
    assert_eq!(power["cost"], "power");
    let p = |t: &serde_json::Value| t["mean_power_W"].as_f64().unwrap();
    eprintln!(
        "mean power: change {:.6e} W, power {:.6e} W",
        p(&change),
        p(&power)
    );
    assert!(p(&power) > 0.0 && p(&power) <= p(&change));
    // danaus-control's (63) trim tolerance (TrimSpec::new) and KKT tolerance.
    assert!(power["residual"].as_f64().unwrap() < 1e-8);
    assert!(power["projected_power_gradient"].as_f64().unwrap() <= danaus_control::KKT_TOLERANCE);
}
