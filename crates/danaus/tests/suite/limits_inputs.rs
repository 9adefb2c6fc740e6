//! The scenario and integrator limits, the sweep's base case under the same limits, and
//! inputs that were silently misread: extra vector elements, positions past round-off, a
//! purely relative tolerance, options that do not apply to the chosen model.

use std::process::Command;

use danaus::analysis_core::sweep::{self, SweepSpec};
use danaus::dynamics::integrate::{IntegratorOptions, MAX_STEPS_LIMIT, Method};
use danaus::resolve::{STEPS_PER_WINGBEAT, integrator_for};
use danaus::scenario::{self, MAX_POSITION};
use danaus::{Duration, Scenario, simulate};

fn danaus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_danaus"))
}

fn scenario_error(text: &str) -> String {
    Scenario::from_toml_str(text, "t.toml")
        .and_then(|s| s.resolve().map(|_| ()))
        .unwrap_err()
        .to_string()
}

const SWEEP: &str = "outputs = [\"forward_speed\"]\n[[parameters]]\nname = \"frequency_hz\"\n\
                     min = 9.0\nmax = 11.0\ncount = 2\n";

fn sweep_error(base: &str) -> String {
    SweepSpec::from_toml_str(&format!("{SWEEP}[base]\n{base}\n"), "s.toml")
        .unwrap_err()
        .to_string()
}

/// Every 3-vector of a scenario takes exactly three numbers: five are an error naming the
/// key (they used to run as the first three), three are read as written.
#[test]
fn three_vectors_take_exactly_three_elements() {
    for (table, key) in [
        ("initial", "position"),
        ("initial", "velocity"),
        ("initial", "angular_velocity"),
        ("dynamics", "wind"),
    ] {
        let e = scenario_error(&format!("[{table}]\n{key} = [9.0, 8.0, 7.0, 6.0, 5.0]\n"));
        assert!(e.contains(&format!("{table}.{key} has 5 elements")), "{e}");
        let s = Scenario::from_toml_str(&format!("[{table}]\n{key} = [0.5, 0.25, 0.125]\n"), "t")
            .unwrap();
        let v = match key {
            "position" => s.initial.position,
            "velocity" => s.initial.velocity,
            "angular_velocity" => s.initial.angular_velocity.unwrap(),
            _ => s.dynamics.wind,
        };
        assert_eq!(v, [0.5, 0.25, 0.125]);
    }
    let e = sweep_error("[base.initial]\nvelocity = [1.0, 0.0, 0.0, 4.0]");
    assert!(e.contains("base.initial.velocity has 4 elements"), "{e}");
}

/// A position of 1e20 m, where the spacing of f64 (1.6e4 m) swamps a wingbeat's 0.1 m and
/// the mean speed rounded to 0, is refused naming the key. At the limit 1e6 m the model
/// is translation invariant (nothing in (63) depends on x): the mean forward speed over a
/// wingbeat matches the run at the origin. Bound: each run's integration error, about
/// rtol = 1e-8 per step of the ~1 m/s velocity over some 200 steps (2e-6 m/s), plus the
/// positions' round-off 2 * 1.2e-10 m over the 0.098 s wingbeat (2.4e-9 m/s).
#[test]
fn the_position_is_bounded_and_translation_invariant_at_the_bound() {
    let e = scenario_error("[initial]\nposition = [1e20, 0.0, 0.0]\n");
    assert!(e.contains("initial.position") && e.contains("1e6"), "{e}");
    let mut s = Scenario::monarch_default();
    s.duration = Duration::Wingbeats(1.0);
    s.output.samples_per_wingbeat = 4;
    let at_origin = simulate(&s).unwrap().summary();
    s.initial.position = [MAX_POSITION, -MAX_POSITION, MAX_POSITION];
    let far = simulate(&s).unwrap().summary();
    assert!(at_origin.forward_speed > 0.5, "{at_origin:?}");
    let bound = 2.0 * 200.0 * 1e-8 + 2.0 * 1.2e-10 / 0.098;
    assert!(
        (far.forward_speed - at_origin.forward_speed).abs() < bound,
        "{far:?} {at_origin:?}"
    );
    assert!(
        (far.climb_rate - at_origin.climb_rate).abs() < bound,
        "{far:?} {at_origin:?}"
    );
    s.initial.position[0] = MAX_POSITION * (1.0 + f64::EPSILON);
    assert!(s.validate("t").is_err());
}

/// `atol = 0` with Dormand-Prince leaves a tolerance of zero on the lateral velocity of a
/// symmetric flight (exactly 0) and underflowed without naming the scenario: refused when
/// read, naming the key.
#[test]
fn a_zero_absolute_tolerance_is_refused_by_key() {
    let e = scenario_error("[integrator]\nrtol = 1e-8\natol = 0.0\n");
    assert!(e.contains("t.toml") && e.contains("integrator.atol"), "{e}");
}

/// `max_steps = 9e18` with `h = 1e-12` hung `simulate`: now the limit is refused by name,
/// and a step that needs more than `max_steps` steps over the run is refused by name
/// before the first step (5 wingbeats / 1e-12 s = 4.9e11 steps).
#[test]
fn the_step_limits_are_refused_by_key_before_running() {
    let e = scenario_error(
        "[integrator]\nmethod = \"rkmk4\"\nh = 1e-12\nmax_steps = 9000000000000000000\n",
    );
    assert!(
        e.contains("max_steps") && e.contains(&MAX_STEPS_LIMIT.to_string()),
        "{e}"
    );
    let t = std::time::Instant::now();
    let e = scenario_error("[integrator]\nmethod = \"rkmk4\"\nh = 1e-12\n");
    assert!(e.contains("integrator") && e.contains("invalid h"), "{e}");
    let e = scenario_error("[integrator]\nh_max = 1e-12\n");
    assert!(e.contains("invalid h_max"), "{e}");
    assert!(t.elapsed().as_secs_f64() < 1.0, "{:?}", t.elapsed());
    // The sweep's base integrator under the same limit.
    let e = sweep_error("[base.integrator]\nmax_steps = 9000000000000000000");
    assert!(
        e.contains("base.integrator") && e.contains("max_steps"),
        "{e}"
    );
}

/// The documented 1e5-wingbeat limit is reachable: the default step limit follows the
/// duration at `STEPS_PER_WINGBEAT` per wingbeat (1e8 at 1e5 wingbeats), and the default
/// integrator takes well under that per wingbeat: measured here on two wingbeats against
/// half the budget. An explicit `max_steps` is kept as written.
#[test]
fn the_default_step_limit_covers_the_longest_run() {
    let mut s = Scenario::monarch_default();
    s.duration = Duration::Wingbeats(scenario::MAX_WINGBEATS);
    s.output.samples_per_wingbeat = 10;
    let r = s.resolve().unwrap();
    assert_eq!(r.integrator().max_steps, MAX_STEPS_LIMIT);
    assert_eq!(
        (STEPS_PER_WINGBEAT * scenario::MAX_WINGBEATS) as usize,
        MAX_STEPS_LIMIT
    );
    s.duration = Duration::Wingbeats(2.0);
    let tr = simulate(&s).unwrap();
    let per_wingbeat = (tr.stats.accepted_steps + tr.stats.rejected_steps) as f64 / 2.0;
    assert!(per_wingbeat < STEPS_PER_WINGBEAT / 2.0, "{:?}", tr.stats);
    // RKMK4 at its usual step: 391 steps per 10.2 Hz wingbeat, inside the budget too.
    let rk = IntegratorOptions::fixed(Method::Rkmk4, 2.5e-4);
    assert!(rk.min_steps(1.0 / 10.2247).unwrap() < STEPS_PER_WINGBEAT);
    let mine = IntegratorOptions {
        max_steps: 1234,
        ..Default::default()
    };
    assert_eq!(integrator_for(&mine, 1e5).max_steps, 1234);
    assert_eq!(
        integrator_for(&IntegratorOptions::default(), 5.0).max_steps,
        1_000_000
    );
}

/// A sweep's `[base]` has a scenario's limits: 1e9 wingbeats (a 64 GB allocation) and
/// 1e5 x 1e4 samples (10 minutes, 7.8 GB) are refused when the spec is read, naming the
/// key; the limits are the scenario's numbers.
#[test]
fn the_sweep_base_has_the_scenario_limits() {
    assert_eq!(sweep::MAX_BASE_WINGBEATS as f64, scenario::MAX_WINGBEATS);
    assert_eq!(
        sweep::MAX_BASE_SAMPLES_PER_WINGBEAT,
        scenario::MAX_SAMPLES_PER_WINGBEAT as usize
    );
    assert_eq!(sweep::MAX_BASE_OUTPUT_SAMPLES, scenario::MAX_OUTPUT_SAMPLES);
    assert_eq!(sweep::MAX_BASE_POSITION, MAX_POSITION);
    let e = sweep_error("wingbeats = 1000000000");
    assert!(e.contains("base.wingbeats") && e.contains("100000"), "{e}");
    let e = sweep_error("wingbeats = 100000\naverage_wingbeats = 5\nsamples_per_wingbeat = 10000");
    assert!(e.contains("base.wingbeats") && e.contains("1000000"), "{e}");
    let e = sweep_error("samples_per_wingbeat = 20000");
    assert!(e.contains("base.samples_per_wingbeat"), "{e}");
    let e = sweep_error("[base.initial]\nposition = [1e20, 0.0, 0.0]");
    assert!(e.contains("base.initial.position"), "{e}");
    SweepSpec::from_toml_str(
        &format!(
            "{SWEEP}[base]\nwingbeats = 100000\naverage_wingbeats = 5\nsamples_per_wingbeat = 10\n"
        ),
        "s",
    )
    .unwrap();
}

/// Options that do not apply to the chosen model are errors, not silently unused:
/// `floquet --joint-damping` with the default model (63), `abdomen-study --open-loop`
/// with only (63). Both fail before any computation.
#[test]
fn options_that_do_not_apply_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for (args, option) in [
        (vec!["floquet", "--joint-damping", "0.5"], "--joint-damping"),
        (
            vec!["floquet", "--model", "thorax", "--joint-frequency", "90"],
            "--joint-frequency",
        ),
        (
            vec!["abdomen-study", "--model", "position", "--open-loop"],
            "--open-loop",
        ),
    ] {
        let o = danaus()
            .args(&args)
            .arg("--out")
            .arg(&out)
            .arg("--no-figures")
            .output()
            .unwrap();
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(option), "{args:?}: {err}");
        assert!(!out.exists());
    }
    use danaus::ModelKind;
    let f = danaus::analysis::floquet_joint_feedback(ModelKind::Full, Some(90.0), None).unwrap();
    assert_eq!((f.frequency_hz, f.damping_ratio), (90.0, 0.7));
    danaus::analysis::check_abdomen_options(Some(ModelKind::PrescribedWings), true).unwrap();
    danaus::analysis::check_abdomen_options(None, true).unwrap();
}
