//! Robustness: the law designed on the nominal Monarch and flown on a perturbed one
//! (`--mismatch`, `[control.robustness]`), and the region of attraction.

use danaus::Scenario;
use danaus::analysis_core::sweep::Shard;
use danaus::control::robustness::merge::merge_regions;
use danaus::control::robustness::{Mismatch, RegionOfAttraction, region_of_attraction};
use danaus::control::{Flight, FlyRequest, fly_trimmed};

use super::control_cli::trim_62;

/// A short flight of the (62) trim under `mismatch`.
fn fly(mismatch: Mismatch, wingbeats: usize) -> Flight {
    let (resolved, trimmed) = trim_62();
    let request = FlyRequest {
        wingbeats,
        mismatch,
        ..FlyRequest::default()
    };
    fly_trimmed(resolved, trimmed, &request, &mut |_| {}, &mut |_| {}).unwrap()
}

/// The wingbeat starts as bits (velocity, attitude, rates, parameters).
fn bits(f: &Flight) -> Vec<u64> {
    f.records
        .iter()
        .flat_map(|r| {
            let mut v: Vec<f64> = r.velocity.iter().copied().collect();
            v.extend(r.euler);
            v.extend(r.angular_velocity.iter().copied());
            v.extend(r.log.params.iter().copied());
            v
        })
        .map(f64::to_bits)
        .collect()
}

/// A nominal mismatch, given key by key, flies the nominal insect: the same flight bit for
/// bit as no mismatch at all.
#[test]
fn a_nominal_mismatch_is_the_nominal_flight_bit_for_bit() {
    let given: Mismatch = "mass=1,inertia=1,wing_area=1,aero=1,wind_x=0,wind_y=0,wind_z=0"
        .parse()
        .unwrap();
    let (a, b) = (fly(Mismatch::default(), 3), fly(given, 3));
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(
        a.report.final_velocity_error_mps.to_bits(),
        b.report.final_velocity_error_mps.to_bits()
    );
}

/// A heavier insect is flown by the law of the nominal one: the design (its closed-loop
/// multipliers) is the same, the first wingbeat starts the same and commands the same
/// parameters, and with the same lift and more weight it ends that wingbeat sinking
/// faster (NED: a larger `v_z`) than the nominal one.
#[test]
fn a_mass_mismatch_changes_the_flight_not_the_design() {
    let nominal = fly(Mismatch::default(), 2);
    let heavy = fly(
        Mismatch {
            mass: 1.1,
            ..Mismatch::default()
        },
        2,
    );
    assert_eq!(
        nominal.report.closed_loop.closed_loop_multipliers,
        heavy.report.closed_loop.closed_loop_multipliers
    );
    assert_eq!(nominal.records[0].log.params, heavy.records[0].log.params);
    assert_eq!(nominal.records[0].velocity, heavy.records[0].velocity);
    let (vz_n, vz_h) = (nominal.records[1].velocity.z, heavy.records[1].velocity.z);
    assert!(vz_h > vz_n + 1e-3, "nominal {vz_n} heavy {vz_h}");
    assert_eq!(heavy.report.mismatch.mass, 1.1);
}

/// Larger inertias about the segments' centres (the masses kept) are flown by the nominal
/// law: the same design and first wingbeat start; the same wing stroke then turns the
/// thorax less, so the body rates at the next start differ, while the mass and so the
/// weight are the nominal ones.
#[test]
fn an_inertia_mismatch_changes_the_rotation_not_the_design() {
    let nominal = fly(Mismatch::default(), 2);
    let stiff = fly(
        Mismatch {
            inertia: 2.0,
            ..Mismatch::default()
        },
        2,
    );
    assert_eq!(
        nominal.report.closed_loop.closed_loop_multipliers,
        stiff.report.closed_loop.closed_loop_multipliers
    );
    assert_eq!(nominal.records[0].log.params, stiff.records[0].log.params);
    let dw = (nominal.records[1].angular_velocity - stiff.records[1].angular_velocity).norm();
    assert!(dw > 1e-3, "{dw}");
    assert_eq!(stiff.report.mismatch.inertia, 2.0);
    let e = "inertia=9".parse::<Mismatch>().unwrap_err().to_string();
    assert!(e.contains("inertia = 9"), "{e}");
}

/// The region of attraction at a fixed seed: the same draws at every scale, so a larger
/// scale of the same starts succeeds no more often here (the smallest scale's starts are
/// within the basin, the largest's tumble); each rate lies in its Wilson interval.
#[test]
fn the_region_of_attraction_shrinks_with_the_perturbation() {
    let (resolved, trimmed) = trim_62();
    let request = FlyRequest {
        wingbeats: 12,
        success_velocity_mps: 5e-2,
        success_attitude_deg: 5.0,
        success_rate_radps: 1.0,
        ..FlyRequest::default()
    };
    let roa = region_of_attraction(
        resolved,
        trimmed,
        &request,
        4,
        &[0.5, 8.0],
        Shard::ALL,
        &|| {},
    )
    .unwrap();
    let rates: Vec<f64> = roa.rows.iter().map(|r| r.success_rate).collect();
    assert!(rates.windows(2).all(|w| w[1] <= w[0]), "{rates:?}");
    assert!(rates[0] > rates[1], "{rates:?}");
    for r in &roa.rows {
        assert!(r.wilson_lower <= r.success_rate && r.success_rate <= r.wilson_upper);
    }
    let csv = roa.to_csv().unwrap();
    assert!(csv.starts_with("scale_nd,runs_count,successes_count,success_rate_nd,"));
    // Two shards read back from their JSON and merged are the unsharded result, byte
    // for byte; a shard given twice or missing is refused naming it.
    let shard = |i| Shard { index: i, count: 2 };
    let parts: Vec<(String, RegionOfAttraction)> = (0..2)
        .map(|i| {
            let r = region_of_attraction(
                resolved,
                trimmed,
                &request,
                4,
                &[0.5, 8.0],
                shard(i),
                &|| {},
            )
            .unwrap();
            let name = format!("shard{i}.json");
            let back = RegionOfAttraction::parse(&name, &r.to_json().unwrap()).unwrap();
            (name, back)
        })
        .collect();
    let merged = merge_regions(&parts).unwrap();
    assert_eq!(merged.to_json().unwrap(), roa.to_json().unwrap());
    let twice = [parts[0].clone(), parts[0].clone()];
    let e = merge_regions(&twice).unwrap_err().to_string();
    assert!(e.contains("shard0.json") && e.contains("twice"), "{e}");
    let e = merge_regions(&parts[..1]).unwrap_err().to_string();
    assert!(e.contains("shard 1/2") && e.contains("missing"), "{e}");
    // A rate edited by hand is refused.
    let json = roa.to_json().unwrap();
    let edited = json.replacen("\"successes\": ", "\"successes\": 1", 1);
    assert_ne!(edited, json);
    let e = RegionOfAttraction::parse("r.json", &edited)
        .unwrap_err()
        .to_string();
    assert!(e.contains("r.json") && e.contains("row 1"), "{e}");
}

/// Bad `--mismatch` text and a bad `[control.robustness]` table are one-line errors
/// naming the key.
#[test]
fn bad_mismatches_name_the_key() {
    use clap::Parser;
    for (arg, key) in [
        ("--mismatch=mass=0", "mass"),
        ("--mismatch=inertia=5", "inertia"),
        ("--mismatch=wind_y=fast", "wind_y"),
    ] {
        let e = danaus::cli::Cli::try_parse_from(["danaus", "fly", arg])
            .unwrap_err()
            .to_string();
        assert!(e.contains(key) && e.contains("--mismatch"), "{arg}: {e}");
    }
    for (table, key) in [
        ("mass = 0.1", "control.robustness.mass"),
        ("aero = 5.0", "control.robustness.aero"),
        ("wind = [0.0, 0.0, 50.0]", "wind_z"),
        ("masss = 1.0", "masss"),
    ] {
        let text = format!("[control.robustness]\n{table}\n");
        let e = Scenario::from_toml_str(&text, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains(key) && !e.contains('\n'), "{table}: {e}");
    }
    let ok = Scenario::from_toml_str("[control.robustness]\nmass = 1.2\n", "s.toml").unwrap();
    assert_eq!(ok.control.robustness.mass, 1.2);
}

/// The command line's new defaults are the request's: the attitude and rate tolerances,
/// no `--mismatch` (the scenario's `[control.robustness]`, nominal by default), and no
/// region of attraction; `--region-of-attraction` needs `--monte-carlo`.
#[test]
fn the_command_line_defaults_are_the_requests() {
    use clap::Parser;
    use danaus::cli::{Cli, Command};
    let f = match Cli::try_parse_from(["danaus", "fly"]).unwrap().command {
        Command::Fly(f) => f,
        c => panic!("{c:?}"),
    };
    let d = FlyRequest::default();
    assert_eq!(f.success_attitude, d.success_attitude_deg);
    assert_eq!(f.success_rate, d.success_rate_radps);
    assert!(f.mismatch.is_none() && d.mismatch.is_nominal());
    assert!(f.region_of_attraction.is_none());
    assert!(Cli::try_parse_from(["danaus", "fly", "--region-of-attraction", "1,2"]).is_err());
    let e = Cli::try_parse_from([
        "danaus",
        "fly",
        "--monte-carlo",
        "4",
        "--region-of-attraction",
        "2,1",
    ])
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("--region-of-attraction") && e.contains("increase"),
        "{e}"
    );
}

/// A Monte Carlo's flights integrate at `MONTE_CARLO_TOLERANCES`, a hundred times looser
/// than the trim's: from three perturbed starts (the default amplitudes at +-1), what a
/// success is decided on (the final velocity error, the RMS velocity, attitude and rate
/// errors over the last ten wingbeats) differs from the flight at the trim's tolerances by
/// less than a hundredth of each default success tolerance, so the looser integrator
/// cannot move a flight across a threshold by more than that margin.
#[test]
fn monte_carlo_tolerances_keep_the_outcome() {
    use danaus::control::monte_carlo::MONTE_CARLO_TOLERANCES;
    let (resolved, trimmed) = trim_62();
    let base = FlyRequest {
        wingbeats: 30,
        ..FlyRequest::default()
    };
    for u in [
        [1.0; 9],
        [-1.0; 9],
        [1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0],
    ] {
        let at = |tolerances| {
            let request = FlyRequest {
                perturbation: base.perturbation.scaled(&u),
                flight_tolerances: tolerances,
                ..base.clone()
            };
            fly_trimmed(resolved, trimmed, &request, &mut |_| {}, &mut |_| {}).unwrap()
        };
        let (tight, loose) = (at(None), at(Some(MONTE_CARLO_TOLERANCES)));
        assert_eq!(tight.records.len(), loose.records.len());
        let (a, b) = (&tight.report, &loose.report);
        let (ca, cb) = (&a.closed_loop, &b.closed_loop);
        for (what, x, y, tolerance) in [
            (
                "final velocity error",
                a.final_velocity_error_mps,
                b.final_velocity_error_mps,
                FlyRequest::DEFAULT_SUCCESS_VELOCITY_MPS,
            ),
            (
                "velocity RMS",
                ca.velocity_error_rms_last10_mps,
                cb.velocity_error_rms_last10_mps,
                FlyRequest::DEFAULT_SUCCESS_VELOCITY_MPS,
            ),
            (
                "attitude RMS",
                ca.attitude_error_rms_last10_deg,
                cb.attitude_error_rms_last10_deg,
                FlyRequest::DEFAULT_SUCCESS_ATTITUDE_DEG,
            ),
            (
                "rate RMS",
                ca.angular_velocity_error_rms_last10_radps,
                cb.angular_velocity_error_rms_last10_radps,
                FlyRequest::DEFAULT_SUCCESS_RATE_RADPS,
            ),
        ] {
            let d = (x - y).abs();
            assert!(d < 1e-2 * tolerance, "{u:?}: the {what} moved by {d:e}");
        }
        assert_eq!(ca.success, cb.success, "{u:?}");
    }
    let bad = FlyRequest {
        flight_tolerances: Some((0.0, 1e-9)),
        ..FlyRequest::default()
    };
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("flight_tolerances") && !e.contains('\n'), "{e}");
}
