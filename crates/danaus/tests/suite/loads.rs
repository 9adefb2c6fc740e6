//! Tethered loads (`danaus::loads`): the cycle means against an independent blade-element
//! sum, the non-dimensional scaling law, mirror symmetry and the hinge power as the rate of
//! aerodynamic work.

use danaus::Resolved;
use danaus::Scenario;
use danaus::aero::{AeroOptions, ChordwiseOptions, QuasiSteadyModel, ThoraxState, WingState};
use danaus::lie::{Mat3, Vec3, WingSide};
use danaus::loads::{LoadsOptions, PowerSource, tethered_loads};
use danaus::morphology::{Insect, PlanformSpec};

fn monarch() -> Resolved {
    Scenario::monarch_default().resolve().unwrap()
}

fn options(wingbeats: usize) -> LoadsOptions {
    LoadsOptions {
        wingbeats,
        samples_per_wingbeat: 64,
        nondimensional: false,
    }
}

/// The force and moment (body frame, about the thorax mass centre) of one wing at `t`,
/// summed here from danaus-aero's per-element forces (`spanwise`, the per-element path,
/// not the accumulated hot path the loads use).
fn element_sum(
    resolved: &Resolved,
    model: &QuasiSteadyModel,
    side: WingSide,
    t: f64,
) -> (Vec3, Vec3) {
    let k = &resolved.kinematics;
    let motion = match side {
        WingSide::Right => k.right_wing(t),
        WingSide::Left => k.left_wing(t),
    };
    let (r, _) = resolved.scenario.initial.thorax_start(k).unwrap();
    let thorax = ThoraxState {
        attitude: r,
        velocity: Vec3::from(resolved.scenario.initial.velocity),
        ..ThoraxState::at_rest()
    };
    let root = match side {
        WingSide::Right => resolved.insect.right_wing_root(),
        WingSide::Left => resolved.insect.left_wing().joint,
    };
    let state = WingState {
        side,
        root,
        attitude: motion.attitude,
        angular_velocity: motion.angular_velocity,
        angular_acceleration: motion.angular_acceleration,
    };
    let s = if side == WingSide::Right { 1.0 } else { -1.0 };
    let wind = Vec3::from(resolved.scenario.dynamics.wind);
    let q = motion.attitude;
    let (mut f, mut m) = (Vec3::zeros(), Vec3::zeros());
    for e in model.spanwise(&thorax, &state, &wind).elements {
        let fb = q * (e.weight * e.force());
        f += fb;
        m += (root + q * Vec3::new(0.0, s * e.r, 0.0)).cross(&fb);
    }
    (f, m)
}

/// The tethered mean is the mean of the per-instant blade-element sums over the last
/// wingbeat's instants; bound 1e-12 relative: the two paths agree per element to 1e-14
/// (danaus-aero's own test of `accumulate` against `terms`), summed over 64 instants.
#[test]
fn the_mean_is_the_mean_of_the_blade_element_sums() {
    let resolved = monarch();
    let o = options(2);
    let run = tethered_loads(&resolved, &o).unwrap();
    let model = QuasiSteadyModel::new(
        resolved.insect.wing(),
        resolved.insect.air_density,
        resolved.scenario.dynamics.aero.clone(),
    )
    .unwrap();
    let period = 1.0 / resolved.frequency();
    let n = o.samples_per_wingbeat;
    let (mut f, mut m) = (Vec3::zeros(), Vec3::zeros());
    for k in 0..n {
        let t = period * (1.0 + k as f64 / n as f64);
        for side in [WingSide::Right, WingSide::Left] {
            let (fk, mk) = element_sum(&resolved, &model, side, t);
            f += fk / n as f64;
            m += mk / n as f64;
        }
    }
    let s = &run.summary;
    let got_f = Vec3::from(s.mean_force_body_N);
    let got_m = Vec3::from(s.mean_moment_body_Nm);
    let scale_f = run
        .series
        .iter()
        .map(|i| i.wings[0].force_body.norm())
        .fold(0.0, f64::max);
    let scale_m = run
        .series
        .iter()
        .map(|i| i.wings[0].moment_body.norm())
        .fold(0.0, f64::max);
    assert!((got_f - f).norm() < 1e-12 * scale_f, "{got_f} vs {f}");
    assert!((got_m - m).norm() < 1e-12 * scale_m, "{got_m} vs {m}");
    // The totals are the sums of the wings, and the inertial force is R times the body one.
    let sum: Vec3 = s
        .per_wing
        .iter()
        .map(|w| Vec3::from(w.mean_force_body_N))
        .sum();
    assert!((sum - got_f).norm() < 1e-15 * scale_f);
    let weight = resolved.insect.mass_model().total_mass() * resolved.insect.gravity;
    assert!((s.weight_ratio + s.mean_force_inertial_N[2] / weight).abs() < 1e-15);
    assert_eq!(s.power_source, PowerSource::Vehicle);
    assert_eq!(run.series.len(), 2 * n + 1);
}

/// Scaling rho by 2, f by 2 and every length by 1/2 (and the held velocity with f R, so
/// the advance ratio stays) multiplies forces by exactly 2 * 4 / 16 (rho f^2 R^4),
/// moments by rho f^2 R^5 and powers by rho f^3 R^5; the non-dimensional outputs do not
/// change. Powers of two make the scaled arithmetic exact up to the few operations that
/// round differently (sqrt, atan2 are correctly rounded, so 1e-12 relative is generous).
#[test]
fn forces_scale_as_rho_f2_r4() {
    let (a, b, c) = (2.0, 2.0, 0.5);
    let base = monarch();
    let mut spec = base.insect.to_spec();
    spec.air_density *= a;
    spec.thorax.length *= c;
    spec.thorax.width *= c;
    spec.abdomen.length *= c;
    spec.abdomen.width *= c;
    let PlanformSpec::Samples(p) = &mut spec.wing.planform else {
        panic!("the Monarch's planform is sampled")
    };
    for v in [&mut p.r, &mut p.leading_edge, &mut p.trailing_edge] {
        v.iter_mut().for_each(|x| *x *= c);
    }
    let mut scaled = base.clone();
    scaled.insect = Insect::from_spec(&spec).unwrap();
    scaled.kinematics = base
        .kinematics
        .with_frequency(b * base.frequency())
        .unwrap();
    scaled.scenario.initial.velocity = base.scenario.initial.velocity.map(|v| v * b * c);
    let run = |r: &Resolved, nondimensional| {
        tethered_loads(
            r,
            &LoadsOptions {
                nondimensional,
                ..options(1)
            },
        )
        .unwrap()
        .summary
    };
    let (s0, s1) = (run(&base, false), run(&scaled, false));
    let kf = a * b * b * c.powi(4);
    let close = |x: [f64; 3], y: [f64; 3], k: f64| {
        let (x, y) = (Vec3::from(x), Vec3::from(y));
        assert!(
            (y - k * x).norm() < 1e-12 * (k * x).norm(),
            "{y} vs {k} * {x}"
        );
    };
    close(s0.mean_force_body_N, s1.mean_force_body_N, kf);
    close(s0.mean_moment_body_Nm, s1.mean_moment_body_Nm, kf * c);
    let kp = kf * c * b;
    assert!((s1.mean_power_W - kp * s0.mean_power_W).abs() < 1e-12 * (kp * s0.mean_power_W).abs());
    let (n0, n1) = (run(&base, true), run(&scaled, true));
    close(n0.mean_force_body_N, n1.mean_force_body_N, 1.0);
    close(n0.mean_moment_body_Nm, n1.mean_moment_body_Nm, 1.0);
    assert!((n0.mean_power_W - n1.mean_power_W).abs() < 1e-12 * n0.mean_power_W.abs());
    assert!(n0.units.starts_with("nondimensional"));
    // The non-dimensional force is the SI force over rho f^2 R^4.
    close(
        s0.mean_force_body_N,
        n0.mean_force_body_N,
        1.0 / s0.scales.force_N,
    );
}

/// A symmetric wingbeat (the left wing the mirror of the right) at zero sideslip: no mean
/// side force, roll or yaw moment; bound 1e-13 of the wing's force and moment scale
/// (mirror images are computed with the same operations up to signs, so to round-off).
#[test]
fn a_symmetric_wingbeat_has_no_side_force_roll_or_yaw() {
    let resolved = monarch();
    assert!(resolved.kinematics.is_symmetric());
    assert_eq!(resolved.scenario.initial.velocity[1], 0.0);
    let run = tethered_loads(&resolved, &options(1)).unwrap();
    let s = &run.summary;
    let f = run
        .series
        .iter()
        .map(|i| i.wings[0].force_body.norm())
        .fold(0.0, f64::max);
    let m = run
        .series
        .iter()
        .map(|i| i.wings[0].moment_body.norm())
        .fold(0.0, f64::max);
    assert!(
        s.mean_force_body_N[1].abs() < 1e-13 * f,
        "{:?}",
        s.mean_force_body_N
    );
    assert!(
        s.mean_moment_body_Nm[0].abs() < 1e-13 * m,
        "{:?}",
        s.mean_moment_body_Nm
    );
    assert!(
        s.mean_moment_body_Nm[2].abs() < 1e-13 * m,
        "{:?}",
        s.mean_moment_body_Nm
    );
    // ... and it lifts: a real test, not all zeros.
    assert!(s.mean_force_inertial_N[2] < -0.1 * s.weight_N);
    let (r, l) = (&s.per_wing[0], &s.per_wing[1]);
    assert!((r.mean_force_body_N[1] + l.mean_force_body_N[1]).abs() < 1e-13 * f);
    assert!((r.mean_power_W - l.mean_power_W).abs() < 1e-12 * r.mean_power_W.abs());
}

/// The hinge power is the rate of aerodynamic work on the wing: with every element force
/// `f` at its chordwise point `p` (the centre-of-pressure law of `ChordwiseOptions`,
/// evaluated here) and the material velocity `v_root + Omega_i x p` of that point, the
/// quadrature of `f . v` equals `vehicle_power - hinge_power`; on a held body at rest it
/// is `-hinge_power`, and the cycle mean of `danaus loads` with the chordwise model is the
/// mean of `-f . v`. Same nodes on both sides, so round-off (1e-12 of the power scale).
#[test]
fn hinge_power_is_the_rate_of_aerodynamic_work() {
    let mut resolved = monarch();
    let cw = ChordwiseOptions::default();
    resolved.scenario.dynamics.aero = AeroOptions {
        chordwise: Some(cw),
        ..AeroOptions::default()
    };
    let insect = resolved.insect.clone();
    let model = QuasiSteadyModel::new(
        insect.wing(),
        insect.air_density,
        resolved.scenario.dynamics.aero.clone(),
    )
    .unwrap();
    let work_rate = |thorax: &ThoraxState, state: &WingState| {
        let v_root = state.attitude.transpose() * (thorax.attitude.transpose() * thorax.velocity);
        let s = if state.side == WingSide::Right {
            1.0
        } else {
            -1.0
        };
        let mut w = 0.0;
        for e in model.spanwise(thorax, state, &Vec3::zeros()).elements {
            let c = e.chord;
            let le = insect.wing().leading_edge(e.r);
            let at = |d: f64| {
                if e.velocity.x >= 0.0 {
                    le - d * c
                } else {
                    le - c + d * c
                }
            };
            let x_tr = at(cw.cp_offset + cw.cp_slope * e.alpha / std::f64::consts::PI);
            for (x, f) in [
                (x_tr, e.lift + e.drag),
                (at(cw.rotational_point), e.rotational),
                (le - 0.5 * c, e.added_mass),
                (0.0, e.rotational_drag),
            ] {
                let p = Vec3::new(x, s * e.r, 0.0);
                w += e.weight * f.dot(&(v_root + state.angular_velocity.cross(&p)));
            }
        }
        w
    };
    let k = &resolved.kinematics;
    let period = 1.0 / k.frequency();
    for velocity in [Vec3::zeros(), Vec3::new(1.0, 0.0, -0.3)] {
        let thorax = ThoraxState {
            attitude: Mat3::identity(),
            velocity,
            ..ThoraxState::at_rest()
        };
        for j in 0..16 {
            let m = k.right_wing(period * j as f64 / 16.0);
            let state = WingState {
                side: WingSide::Right,
                root: insect.right_wing_root(),
                attitude: m.attitude,
                angular_velocity: m.angular_velocity,
                angular_acceleration: m.angular_acceleration,
            };
            let h = model.hinge_load(&thorax, &state, &Vec3::zeros());
            let w = work_rate(&thorax, &state);
            let scale = h.hinge_power.abs().max(h.vehicle_power.abs());
            assert!(
                (w - (h.vehicle_power - h.hinge_power)).abs() < 1e-12 * scale,
                "t {j}/16: work rate {w} vs {} - {}",
                h.vehicle_power,
                h.hinge_power
            );
        }
    }
    // The loads command at rest, chordwise on: its mean power is the mean of -f . v.
    resolved.scenario.initial.velocity = [0.0; 3];
    resolved.scenario.initial.thorax_pitch = Some(0.0);
    let o = options(1);
    let run = tethered_loads(&resolved, &o).unwrap();
    assert_eq!(run.summary.power_source, PowerSource::Hinge);
    let at_rest = ThoraxState::at_rest();
    let mut mean = 0.0;
    for j in 0..o.samples_per_wingbeat {
        let t = period * j as f64 / o.samples_per_wingbeat as f64;
        for (side, m, root) in [
            (WingSide::Right, k.right_wing(t), insect.right_wing_root()),
            (WingSide::Left, k.left_wing(t), insect.left_wing().joint),
        ] {
            let state = WingState {
                side,
                root,
                attitude: m.attitude,
                angular_velocity: m.angular_velocity,
                angular_acceleration: m.angular_acceleration,
            };
            mean -= work_rate(&at_rest, &state) / o.samples_per_wingbeat as f64;
        }
    }
    let p = run.summary.mean_power_W;
    assert!(p > 0.0, "the wings work against the air: {p}");
    assert!((p - mean).abs() < 1e-12 * p, "{p} vs {mean}");
}

fn scenario(file: &str) -> Resolved {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/scenarios")
        .join(file);
    Scenario::load(&path).unwrap().resolve().unwrap()
}

/// The loads of the four-winged test insect are the sums over its pairs, each pair run
/// alone on its own kinematics (`tethered_loads_of` with that pair's two wings); the hind
/// pair's moment about the thorax centre is its force's moment from its own hinge. Means are
/// sums of the same terms, so the bound is round-off (1e-12 of the pair's scale).
#[test]
fn four_wing_loads_are_the_sums_over_the_pairs() {
    use danaus::loads::{HeldBody, Scales, tethered_loads_of, wing_pair};
    let resolved = scenario("dragonfly_like_hover.toml");
    let insect = &resolved.insect;
    assert_eq!(insect.wing_pair_count(), 2);
    let o = options(1);
    let all = tethered_loads(&resolved, &o).unwrap().summary;
    let names: Vec<&str> = all.per_wing.iter().map(|w| w.name.as_str()).collect();
    assert_eq!(names, ["right", "left", "hind_right", "hind_left"]);
    let kinematics = resolved.pair_kinematics().unwrap();
    // The hind pair leads by a quarter wingbeat: its kinematics differ from the fore pair's.
    let t = 0.1 / kinematics[0].frequency();
    assert!(
        (kinematics[1].right_wing(t).attitude - kinematics[0].right_wing(t).attitude).norm() > 0.1
    );
    let body = HeldBody {
        name: "pair".into(),
        attitude: Mat3::identity(),
        velocity: Vec3::zeros(),
        wind: Vec3::zeros(),
        t0: 0.0,
        frequency: kinematics[0].frequency(),
        weight: insect.total_mass() * insect.gravity,
        scales: Scales::new(
            insect.wing().span(),
            kinematics[0].frequency(),
            insect.air_density,
        ),
    };
    let mut sum_f = Vec3::zeros();
    let mut sum_m = Vec3::zeros();
    let mut sum_p = 0.0;
    for (k, (pair, kin)) in insect.wing_pairs().iter().zip(&kinematics).enumerate() {
        let wings = wing_pair(
            "",
            &pair.planform,
            pair.right.joint,
            insect.air_density,
            &AeroOptions::default(),
            kin,
        )
        .unwrap();
        let alone = tethered_loads_of(&wings, &body, &o).unwrap().summary;
        sum_f += Vec3::from(alone.mean_force_body_N);
        sum_m += Vec3::from(alone.mean_moment_body_Nm);
        sum_p += alone.mean_power_W;
        // The same wings inside the four-wing run.
        let inside = &all.per_wing[2 * k];
        assert!(
            (Vec3::from(inside.mean_force_body_N)
                - Vec3::from(alone.per_wing[0].mean_force_body_N))
            .norm()
                < 1e-15 * Vec3::from(alone.mean_force_body_N).norm().max(1e-30)
        );
    }
    let f = Vec3::from(all.mean_force_body_N);
    assert!((f - sum_f).norm() < 1e-12 * f.norm(), "{f} vs {sum_f}");
    assert!(
        (Vec3::from(all.mean_moment_body_Nm) - sum_m).norm()
            < 1e-12 * sum_m.norm().max(f.norm() * 1e-2)
    );
    assert!((all.mean_power_W - sum_p).abs() < 1e-12 * sum_p.abs());
    // Left/right symmetric pairs: no side force, roll or yaw.
    assert!(f.y.abs() < 1e-12 * f.norm());
    assert!(all.mean_moment_body_Nm[0].abs() < 1e-12 * sum_m.norm().max(1e-3 * f.norm()));
    // Weight of all four wings and the body.
    assert!((all.weight_N - insect.total_mass() * insect.gravity).abs() < 1e-18);
}

/// A hind pair identical to the fore pair (same planform, mass, kinematics) hinged at
/// `x = -d` while the fore pair is at `x = +d`: the same forces (the hinge position does
/// not change the flow of a body at rest that does not rotate), and moments about the
/// thorax centre that differ by `(mu_f - mu_h) x F`, the moment transfer (round-off).
#[test]
fn fore_and_hind_mirror_pairs_differ_only_by_the_moment_transfer() {
    let mut resolved = scenario("dragonfly_like_hover.toml");
    let d = 4.0e-3;
    let mut spec = resolved.insect.to_spec();
    spec.wing.root = Some([d, 3.5e-3, 0.0]);
    spec.wing_pairs[0].planform = spec.wing.planform.clone();
    spec.wing_pairs[0].mass = spec.wing.mass;
    spec.wing_pairs[0].root = [-d, 3.5e-3, 0.0];
    resolved.insect = Insect::from_spec(&spec).unwrap();
    resolved.scenario.pair_kinematics.clear();
    let s = tethered_loads(&resolved, &options(1)).unwrap().summary;
    let (fore, hind) = (&s.per_wing[0], &s.per_wing[2]);
    let (ff, fh) = (
        Vec3::from(fore.mean_force_body_N),
        Vec3::from(hind.mean_force_body_N),
    );
    assert!((ff - fh).norm() < 1e-15 * ff.norm(), "{ff} vs {fh}");
    // Means of instantaneous transfers: (mu_f - mu_h) x mean F, mu constant.
    let transfer = Vec3::new(2.0 * d, 0.0, 0.0).cross(&ff);
    let dm = Vec3::from(fore.mean_moment_body_Nm) - Vec3::from(hind.mean_moment_body_Nm);
    assert!(
        (dm - transfer).norm() < 1e-12 * transfer.norm(),
        "{dm} vs {transfer}"
    );
}

// ---- Species in scenarios: a species file's [aero] under the scenario's [dynamics.aero].

/// A scenario in a temporary directory beside a copy of a species file (with `edit`
/// applied to the species text), its `[dynamics.aero]` given as `aero`.
fn species_scenario(
    species: &str,
    edit: &dyn Fn(String) -> String,
    aero: &str,
) -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/species")
        .join(species);
    let text = edit(std::fs::read_to_string(src).unwrap());
    std::fs::write(dir.path().join(species), text).unwrap();
    let scenario = format!("morphology = {{ file = \"{species}\" }}\n{aero}");
    let path = dir.path().join("s.toml");
    std::fs::write(&path, scenario).unwrap();
    (dir, path)
}

#[test]
fn a_species_aero_table_reaches_the_scenario_and_is_overridden_key_by_key() {
    use danaus::aero::{BermanWang, CoefficientModel};
    let hover = scenario("fruit_fly_hover.toml");
    let aero = &hover.scenario.dynamics.aero;
    assert_eq!(
        aero.coefficients,
        CoefficientModel::BermanWang(BermanWang::FRUIT_FLY)
    );
    assert_eq!(aero.pitch_axis, 0.25);
    assert_eq!(aero.rotational_coefficient(), std::f64::consts::FRAC_PI_2);
    // Keys the scenario writes win, also when they are danaus-aero's defaults (0.5); the
    // others stay the species'.
    let (_d, p) = species_scenario(
        "fruit_fly.toml",
        &|t| t,
        "[dynamics.aero]\nnodes = 20\npitch_axis = 0.5\n",
    );
    let r = Scenario::load(&p).unwrap().resolve().unwrap();
    let a = &r.scenario.dynamics.aero;
    assert_eq!((a.nodes, a.pitch_axis), (20, 0.5));
    assert_eq!(
        a.coefficients,
        CoefficientModel::BermanWang(BermanWang::FRUIT_FLY)
    );
    // The coefficient model is replaced as a whole.
    let (_d, p) = species_scenario(
        "hawkmoth.toml",
        &|t| t,
        "[dynamics.aero.coefficients]\nmodel = \"sane-dickinson\"\n",
    );
    let r = Scenario::load(&p).unwrap().resolve().unwrap();
    assert_eq!(
        r.scenario.dynamics.aero.coefficients,
        CoefficientModel::default()
    );
    assert_eq!(r.scenario.dynamics.aero.pitch_axis, 0.25);
    // A scenario built in code overrides what differs from the defaults.
    let mut s = Scenario::load(&p).unwrap();
    s.aero_keys = None;
    s.dynamics.aero.nodes = 9;
    let r = s.resolve().unwrap();
    assert_eq!(r.scenario.dynamics.aero.nodes, 9);
    assert_eq!(
        r.scenario.dynamics.aero.coefficients,
        CoefficientModel::BermanWang(BermanWang::HAWKMOTH)
    );
    // The Monarch has no [aero]: the scenario's options as they are.
    assert_eq!(monarch().scenario.dynamics.aero, AeroOptions::default());
}

#[test]
fn errors_in_a_species_aero_table_name_the_file_and_the_key() {
    let (_d, p) = species_scenario(
        "bumblebee.toml",
        &|t| t.replace("pitch_axis = 0.25", "pitch_axs = 0.25"),
        "",
    );
    let e = Scenario::load(&p)
        .unwrap()
        .resolve()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bumblebee.toml") && e.contains("pitch_axs"),
        "{e}"
    );
    let (_d, p) = species_scenario(
        "bumblebee.toml",
        &|t| t.replace("pitch_axis = 0.25", "pitch_axis = 1.5"),
        "",
    );
    let e = Scenario::load(&p)
        .unwrap()
        .resolve()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bumblebee.toml") && e.contains("pitch_axis"),
        "{e}"
    );
    // A mistyped coefficient names its key (read as the model's own type) on one line.
    let (_d, p) = species_scenario(
        "bumblebee.toml",
        &|t| t.replace("c_t = 1.341", "c_t = \"big\""),
        "",
    );
    let e = Scenario::load(&p)
        .unwrap()
        .resolve()
        .unwrap_err()
        .to_string();
    assert!(e.contains("bumblebee.toml") && e.contains("c_t"), "{e}");
    assert!(!e.contains('\n'), "{e}");
    // A scenario key out of range over a valid species table names both.
    let (_d, p) = species_scenario(
        "bumblebee.toml",
        &|t| t,
        "[dynamics.aero]\npitch_axis = 2.0\n",
    );
    let e = Scenario::load(&p).map(|s| s.resolve());
    let e = match e {
        Err(e) | Ok(Err(e)) => e.to_string(),
        Ok(Ok(_)) => panic!("pitch_axis = 2 accepted"),
    };
    assert!(e.contains("pitch_axis"), "{e}");
}

/// The hover scenarios' tethered weight ratios (printed for the report): positive lift of
/// the order of the weight; with the illustrative kinematics (not Berman & Wang's optimal
/// ones) a ratio between 0.3 and 3 is all that can be asked.
#[test]
fn hover_scenarios_lift_their_weight_roughly() {
    for file in [
        "fruit_fly_hover.toml",
        "bumblebee_hover.toml",
        "hawkmoth_hover.toml",
    ] {
        let r = scenario(file);
        let s = tethered_loads(&r, &LoadsOptions::default())
            .unwrap()
            .summary;
        eprintln!(
            "{file}: weight ratio {:.4}, mean force inertial {:?} N, power {:.4e} W",
            s.weight_ratio, s.mean_force_inertial_N, s.mean_power_W
        );
        assert!(
            s.weight_ratio > 0.3 && s.weight_ratio < 3.0,
            "{file}: {}",
            s.weight_ratio
        );
        // A horizontal stroke plane and a symmetric stroke: no mean horizontal force.
        assert!(
            s.mean_force_inertial_N[0].abs() < 1e-9 * s.weight_N,
            "{file}: {:?}",
            s.mean_force_inertial_N
        );
    }
}

/// `danaus loads` end to end (through the library's command line): one run directory with
/// loads.json (the interface keys), loads.csv (units in the header, one row per instant of
/// every wingbeat run) and the manifest; `--nondimensional` says so; bad arguments fail.
#[test]
fn the_loads_command_writes_json_csv_and_manifest() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("loads");
    let hover = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/scenarios/fruit_fly_hover.toml");
    danaus::cli::run_args([
        "danaus".as_ref(),
        "-q".as_ref(),
        "loads".as_ref(),
        hover.as_os_str(),
        "--wingbeats".as_ref(),
        "2".as_ref(),
        "--no-figures".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ])
    .unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("loads.json")).unwrap()).unwrap();
    for key in [
        "mean_force_body_N",
        "mean_force_inertial_N",
        "mean_moment_body_Nm",
        "mean_power_W",
        "per_wing",
        "weight_ratio",
        "power_source",
        "units",
    ] {
        assert!(json.get(key).is_some(), "loads.json lacks {key}");
    }
    assert_eq!(json["units"], "SI");
    assert_eq!(json["per_wing"].as_array().unwrap().len(), 2);
    let csv = std::fs::read_to_string(out.join("loads.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t_s,f_right_body_x_N,"), "{header}");
    assert!(header.ends_with(",power_W"), "{header}");
    // 2 wingbeats x 200 instants (the scenario's samples_per_wingbeat) + the end.
    assert_eq!(csv.lines().count(), 1 + 2 * 200 + 1);
    let manifest = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    assert!(
        manifest.contains("loads.json") && manifest.contains("loads.csv"),
        "{manifest}"
    );
    danaus::cli::run_args([
        "danaus".as_ref(),
        "-q".as_ref(),
        "loads".as_ref(),
        hover.as_os_str(),
        "--nondimensional".as_ref(),
        "--no-figures".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ])
    .unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("loads.json")).unwrap()).unwrap();
    assert!(
        json["units"]
            .as_str()
            .unwrap()
            .starts_with("nondimensional")
    );
    let csv = std::fs::read_to_string(out.join("loads.csv")).unwrap();
    assert!(csv.starts_with("t_nd,f_right_body_x_nd,"));
    let e = danaus::cli::run_args([
        "danaus",
        "-q",
        "loads",
        "--wingbeats",
        "0",
        "--no-figures",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(e.contains("--wingbeats 0"), "{e}");
}
