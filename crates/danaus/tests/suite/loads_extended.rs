//! Tethered loads with the aerodynamic profiles (issue 20): every output names its
//! profile; with `extended`, the induced flow is a verified fixed point of the momentum
//! balance, vanishes in vacuum and for a wing at rest, and splits the blade-element power
//! exactly; the body loads are mirror symmetric and vanish at rest in still air.

use danaus::Scenario;
use danaus::aero::{QuasiSteadyModel, ThoraxState, WingState};
use danaus::kinematics::Angle;
use danaus::lie::{Vec3, WingSide};
use danaus::loads::{LoadsOptions, TetheredRun, tethered_loads};
use danaus::species::with_profile;

fn scenario_file(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/scenarios")
        .join(name)
}

fn extended(mut scenario: Scenario) -> danaus::Resolved {
    scenario.dynamics.aero = with_profile(&scenario, "extended").unwrap();
    scenario.resolve().unwrap()
}

fn run(resolved: &danaus::Resolved, samples: usize) -> TetheredRun {
    tethered_loads(
        resolved,
        &LoadsOptions {
            wingbeats: 1,
            samples_per_wingbeat: samples,
            nondimensional: false,
        },
    )
    .unwrap()
}

fn fruit_fly() -> Scenario {
    Scenario::load(&scenario_file("fruit_fly_hover.toml")).unwrap()
}

/// The shipped paper scenarios name their profile, and `loads.json` repeats it; the
/// `paper` path leaves the loads exactly as the scenario without the key computes them.
#[test]
fn outputs_name_the_profile_and_paper_is_unchanged() {
    let paper = Scenario::monarch_default();
    assert_eq!(paper.dynamics.aero.profile.name(), "paper");
    let as_run = Scenario::load(&scenario_file("monarch_paper_asrun.toml")).unwrap();
    assert_eq!(as_run.dynamics.aero.profile.name(), "as-run");
    let r = run(&paper.clone().resolve().unwrap(), 32);
    assert_eq!(r.summary.profile, "paper");
    assert!(r.summary.induced.is_none() && r.summary.bodies.is_empty());
    let mut bare = paper;
    bare.dynamics.aero = danaus::aero::AeroOptions::default();
    bare.aero_keys = None;
    let b = run(&bare.resolve().unwrap(), 32);
    assert_eq!(b.summary.mean_force_body_N, r.summary.mean_force_body_N);
    assert_eq!(b.summary.mean_power_W, r.summary.mean_power_W);
    let e = with_profile(&Scenario::monarch_default(), "fast").unwrap_err();
    assert!(e.to_string().contains("--profile fast"), "{e}");
}

/// Vacuum as a limit: the blade-element forces are linear in the density and the momentum
/// balance `T = 2 rho A |v_i|^2` (hover) divides it out, so the induced velocity does not
/// depend on `rho` while the force scales with it (the model refuses `rho = 0` itself, so
/// "no induced flow in vacuum" holds only as the convention of `momentum_inflow` at
/// exactly zero). With `rho / 4` (a power of two: the scaled arithmetic is exact up to the
/// sqrt and the fixed point's stopping rule) the velocities agree to the fixed point's
/// `2 tol` and the forces to round-off times 4. A wing at rest (every wing angle held at
/// its mean) on a body at rest in still air has no force and no disc: exactly zero.
#[test]
fn the_induced_flow_is_density_free_and_zero_for_a_wing_at_rest() {
    let dense = extended(fruit_fly());
    let tol = danaus::loads::induced::fixed_point_tolerance(&dense.scenario.dynamics.aero.induced);
    let mut thin = dense.clone();
    thin.insect.air_density /= 4.0;
    let (a, b) = (run(&dense, 32).summary, run(&thin, 32).summary);
    let (va, vb) = (
        Vec3::from(a.induced.as_ref().unwrap().pairs[0].induced_velocity_mps),
        Vec3::from(b.induced.as_ref().unwrap().pairs[0].induced_velocity_mps),
    );
    assert!((va - vb).norm() <= 4.0 * tol * va.norm(), "{va} vs {vb}");
    let (fa, fb) = (
        Vec3::from(a.per_wing[0].mean_force_body_N),
        Vec3::from(b.per_wing[0].mean_force_body_N),
    );
    assert!((fa - 4.0 * fb).norm() <= 1e-9 * fa.norm(), "{fa} vs {fb}");

    let mut still = extended(fruit_fly());
    for a in [Angle::Phi, Angle::Theta, Angle::Psi] {
        still.kinematics = still.kinematics.scale_amplitude(a, 0.0).unwrap();
    }
    let s = run(&still, 32).summary;
    let i = s.induced.unwrap();
    assert_eq!(i.pairs[0].induced_velocity_mps, [0.0; 3]);
    assert_eq!(i.pairs[0].iterations, 0);
    assert_eq!(s.mean_force_body_N, [0.0; 3]);
}

/// The fixed point checked from its outputs alone: the pair's mean force at the returned
/// induced velocity (the sum of its wings' inertial means) gives `T = |F|`, and in hover
/// the momentum balance is the closed form `|v_i| = sqrt(T / (2 rho A))` with `v_i`
/// opposite to `F`. The loop stops when a step changes `v_i` by at most `tol |v_i|`; the
/// momentum solve's own residual is at most 1e-12 in `T`, i.e. half that in `v`: `2 tol`
/// bounds both (`tol` the fixed point's tolerance, `fixed_point_tolerance`).
#[test]
fn the_hover_fixed_point_satisfies_the_momentum_balance() {
    let resolved = extended(fruit_fly());
    let tol =
        danaus::loads::induced::fixed_point_tolerance(&resolved.scenario.dynamics.aero.induced);
    let s = run(&resolved, 64).summary;
    let i = s.induced.as_ref().unwrap();
    let p = &i.pairs[0];
    let f: Vec3 = s
        .per_wing
        .iter()
        .map(|w| Vec3::from(w.mean_force_inertial_N))
        .sum();
    let v = Vec3::from(p.induced_velocity_mps);
    let rho = resolved.insect.air_density;
    let v_h = (f.norm() / (2.0 * rho * p.disc_area_m2)).sqrt();
    assert!(v.norm() > 0.1, "{v}"); // a real downwash, of order 1 m/s
    assert!(
        (v.norm() - v_h).abs() <= 2.0 * tol * v_h,
        "{} vs {v_h}",
        v.norm()
    );
    assert!(
        (v / v.norm() + f / f.norm()).norm() <= 2.0 * tol,
        "{v} vs {f}"
    );
    assert!((p.thrust_N - f.norm()).abs() <= 1e-12 * f.norm());
    assert!(p.iterations >= 2 && p.residual_mps <= 2.0 * tol * v.norm());
    // The disc: A = Phi R^2 with the scenario's 140 deg stroke.
    let span = resolved.insect.wing().span();
    let phi = p.stroke_amplitude_deg.to_radians();
    assert!((p.stroke_amplitude_deg - 140.0).abs() < 1e-9);
    assert!((p.disc_area_m2 - phi * span * span).abs() <= 1e-15 * p.disc_area_m2);
    // The wake lowers the lift it is made of.
    assert!(i.wake_share.total().force_body_N[2] > 0.0);
}

/// The power split that holds exactly for the blade elements: at every instant the vehicle
/// power of a wing is `-sum_e w_e f_e . (U_e + Q^T R^T v_i)` (the forces lie in the chord
/// plane, so only the in-plane part of the air's velocity counts), i.e. the power relative
/// to the air `P_rel = -sum_e w_e f_e . U_e` plus `-F . v_i`. So the mean vehicle power
/// with the wake is `P_rel + wake_work`, `wake_work = -F . v_i`, to round-off (the two
/// span paths agree to ~1e-14); and at the fixed point `-F . v_i = T |v_i|` up to the
/// alignment bound of the previous test. The induced power `k T |v_i|` is that times `k`.
#[test]
fn the_wake_adds_exactly_its_work_to_the_blade_element_power() {
    // The vehicle power of forces on the span axis: `extended` without its chordwise
    // points and its added mass (whose Kirchhoff moment and lever arms do work that
    // `f_e . U_e` does not see; the hinge power of the chordwise model includes it).
    let mut resolved = extended(fruit_fly());
    resolved.scenario.dynamics.aero.chordwise = None;
    resolved.scenario.dynamics.aero.added_mass = false;
    let aero = resolved.scenario.dynamics.aero.clone();
    let tol = danaus::loads::induced::fixed_point_tolerance(&aero.induced);
    let n = 64;
    let r = run(&resolved, n);
    let s = &r.summary;
    let i = s.induced.as_ref().unwrap();
    let p = &i.pairs[0];
    let v = Vec3::from(p.induced_velocity_mps);
    // The species' Berman-Wang table replaces the profile's coefficients (species first).
    assert!(aero.validate().is_ok(), "{:?}", aero.coefficients);
    let model =
        QuasiSteadyModel::new(resolved.insect.wing(), resolved.insect.air_density, aero).unwrap();
    let k = &resolved.kinematics;
    let (attitude, _) = resolved.scenario.initial.thorax_start(k).unwrap();
    let thorax = ThoraxState {
        attitude,
        ..ThoraxState::at_rest()
    };
    let mut p_rel = 0.0;
    for j in 0..n {
        let t = resolved.scenario.initial.time + k.period() * j as f64 / n as f64;
        for (side, motion, root) in [
            (
                WingSide::Right,
                k.right_wing(t),
                resolved.insect.right_wing_root(),
            ),
            (
                WingSide::Left,
                k.left_wing(t),
                resolved.insect.left_wing().joint,
            ),
        ] {
            let state = WingState {
                side,
                root,
                attitude: motion.attitude,
                angular_velocity: motion.angular_velocity,
                angular_acceleration: motion.angular_acceleration,
            };
            for e in model.spanwise(&thorax, &state, &v).elements {
                p_rel -= e.weight * e.force().dot(&e.velocity) / n as f64;
            }
        }
    }
    let wings: f64 = s.per_wing.iter().map(|w| w.mean_power_W).sum();
    assert!(
        (wings - (p_rel + p.wake_work_W)).abs() <= 1e-12 * wings.abs(),
        "{wings} vs {p_rel} + {}",
        p.wake_work_W
    );
    let ideal = p.thrust_N * v.norm();
    assert!((p.wake_work_W - ideal).abs() <= 2.0 * tol * ideal);
    let k_factor = resolved.scenario.dynamics.aero.induced.induced_power_factor;
    assert!((p.induced_power_W - k_factor * ideal).abs() <= 1e-15 * p.induced_power_W);
    // The wake's share of the power is its work plus the change of the power relative to
    // the air: the two reported means are consistent with that split.
    let share = wings - i.mean_power_without_wake_W;
    assert!((i.wake_share.total().power_W - share).abs() <= 1e-12 * wings.abs());
}

/// Mirror symmetry of the body loads: the Monarch held with sideslip `+v` and `-v` gives
/// body forces mirrored in `b_x`-`b_z` (`F_y` flips, `F_x`, `F_z` stay) and moments as
/// axial vectors (`M_x`, `M_z` flip, `M_y` stays), to round-off; at rest in still air the
/// bodies carry nothing.
#[test]
fn body_loads_are_mirror_symmetric_and_vanish_at_rest() {
    let held = |velocity: [f64; 3]| {
        let mut s = Scenario::monarch_default();
        s.initial.velocity = velocity;
        run(&extended(s), 16).summary.bodies
    };
    let (a, b) = (held([1.0, 0.3, -0.3]), held([1.0, -0.3, -0.3]));
    assert_eq!(a.len(), 2);
    for (x, y) in a.iter().zip(&b) {
        let (fa, fb) = (
            Vec3::from(x.means.force_body_N),
            Vec3::from(y.means.force_body_N),
        );
        let (ma, mb) = (
            Vec3::from(x.means.moment_body_Nm),
            Vec3::from(y.means.moment_body_Nm),
        );
        let (sf, sm) = (1e-13 * fa.norm(), 1e-13 * ma.norm().max(fa.norm() * 1e-3));
        assert!(fa.norm() > 0.0, "{}", x.name);
        assert!(
            (fa.x - fb.x).abs() <= sf && (fa.z - fb.z).abs() <= sf && (fa.y + fb.y).abs() <= sf
        );
        assert!(
            (ma.x + mb.x).abs() <= sm && (ma.y - mb.y).abs() <= sm && (ma.z + mb.z).abs() <= sm
        );
    }
    let mut rest = Scenario::monarch_default();
    rest.initial.velocity = [0.0; 3];
    let mut resolved = extended(rest);
    resolved.kinematics = resolved
        .kinematics
        .scale_amplitude(Angle::AbdomenPitch, 0.0)
        .unwrap();
    for body in run(&resolved, 16).summary.bodies {
        assert_eq!(body.means.force_body_N, [0.0; 3], "{}", body.name);
        assert_eq!(body.means.moment_body_Nm, [0.0; 3], "{}", body.name);
    }
}

/// A fixed point that cannot converge in the allowed iterations is a one-line typed error
/// naming the key; `danaus loads --profile extended` writes the profile and the induced
/// report into `loads.json` and the manifest.
#[test]
fn a_fixed_point_out_of_iterations_names_the_key_and_the_command_reports_it() {
    let mut scenario = fruit_fly();
    scenario.dynamics.aero = with_profile(&scenario, "extended").unwrap();
    scenario.dynamics.aero.induced.max_iterations = 1;
    let e = tethered_loads(&scenario.resolve().unwrap(), &LoadsOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("[dynamics.aero.induced] max_iterations = 1"),
        "{e}"
    );
    assert_eq!(e.lines().count(), 1);

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("loads");
    let hover = scenario_file("fruit_fly_hover.toml");
    danaus::cli::run_args([
        "danaus".as_ref(),
        "-q".as_ref(),
        "loads".as_ref(),
        hover.as_os_str(),
        "--profile".as_ref(),
        "extended".as_ref(),
        "--wingbeats".as_ref(),
        "1".as_ref(),
        "--no-figures".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ])
    .unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("loads.json")).unwrap()).unwrap();
    assert_eq!(json["profile"], "extended");
    assert!(json["induced"]["pairs"][0]["iterations"].as_u64().unwrap() >= 2);
    assert_eq!(json["bodies"].as_array().unwrap().len(), 2);
    let manifest = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    assert!(manifest.contains("\"aero_profile\""), "{manifest}");
}
