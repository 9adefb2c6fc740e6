//! Forces at their chordwise points: the hinge power is the rate of work of the element
//! forces through the wing's relative rotation, the vehicle power the rest of the rate of
//! aerodynamic work; with the model off the paper's load is untouched; mirror symmetry.

use danaus_aero::{AeroOptions, ChordwiseOptions, QuasiSteadyModel, ThoraxState, WingState};
use danaus_lie::so3;
use danaus_lie::{Mat3, Vec3, WingSide};
use danaus_morphology::Insect;

fn states(side: WingSide) -> (ThoraxState, WingState) {
    let m = if side == WingSide::Right { 1.0 } else { -1.0 };
    let thorax = ThoraxState {
        attitude: so3::exp(&Vec3::new(0.0, 0.3, 0.0)),
        velocity: Vec3::new(1.0, 0.0, -0.3),
        angular_velocity: Vec3::new(0.0, 2.0, 0.0),
        acceleration: Vec3::new(0.5, 0.0, 2.0),
        angular_acceleration: Vec3::new(0.0, -30.0, 0.0),
    };
    let monarch = Insect::monarch();
    let root = if side == WingSide::Right {
        monarch.right_wing_root()
    } else {
        monarch.left_wing().joint
    };
    // A mirrored pair of wing states: flapping, feathering and deviating (mirror y -> -y
    // maps an angular velocity (a, b, c) to (-a, b, -c) and Q to M Q M).
    let mirror = Mat3::from_diagonal(&Vec3::new(1.0, m, 1.0));
    let q = so3::exp(&Vec3::new(0.4, 0.5, 0.1));
    let wing = WingState {
        side,
        root,
        attitude: mirror * q * mirror,
        angular_velocity: Vec3::new(m * 25.0, 40.0, m * 5.0),
        angular_acceleration: Vec3::new(m * 300.0, -800.0, m * 50.0),
    };
    (thorax, wing)
}

fn model(nodes: usize, chordwise: Option<ChordwiseOptions>) -> QuasiSteadyModel {
    let monarch = Insect::monarch();
    let options = AeroOptions {
        nodes,
        chordwise,
        added_mass: true,
        ..Default::default()
    };
    QuasiSteadyModel::new(monarch.wing(), monarch.air_density, options).unwrap()
}

/// `(relative, absolute)` rates of work of the element forces, each at the chordwise point
/// the test places itself from the planform's edges, with the point's velocity through the
/// wing's relative rotation `Omega_i x p` and its full inertial velocity
/// `v_root + W x p`, `W = Q^T Omega + Omega_i` (no twist here).
fn work_rates(model: &QuasiSteadyModel, o: &ChordwiseOptions, side: WingSide) -> (f64, f64) {
    let monarch = Insect::monarch();
    let planform = monarch.wing();
    let (thorax, wing) = states(side);
    let dist = model.spanwise(&thorax, &wing, &Vec3::zeros());
    let s = if side == WingSide::Right { 1.0 } else { -1.0 };
    let q_t = wing.attitude.transpose();
    let v_root = q_t
        * (thorax.attitude.transpose() * thorax.velocity
            + thorax.angular_velocity.cross(&wing.root));
    let w_abs = q_t * thorax.angular_velocity + wing.angular_velocity;
    let (mut rel, mut abs) = (0.0, 0.0);
    for e in &dist.elements {
        let le = planform.leading_edge(e.r);
        let te = planform.trailing_edge(e.r);
        let from_flow_edge = |d: f64| {
            if e.velocity.x >= 0.0 {
                le - d * e.chord
            } else {
                te + d * e.chord
            }
        };
        let x_cp = from_flow_edge(o.cp_offset + o.cp_slope * e.alpha / std::f64::consts::PI);
        for (x, f) in [
            (x_cp, e.lift + e.drag),
            (from_flow_edge(o.rotational_point), e.rotational),
            (0.5 * (le + te), e.added_mass),
            (0.0, e.rotational_drag),
        ] {
            let p = Vec3::new(x, s * e.r, 0.0);
            rel += e.weight * f.dot(&wing.angular_velocity.cross(&p));
            abs += e.weight * f.dot(&(v_root + w_abs.cross(&p)));
        }
    }
    (rel, abs)
}

#[test]
fn hinge_power_is_the_rate_of_work_of_the_forces_at_their_points() {
    let o = ChordwiseOptions::default();
    // Reference: 96 nodes per smooth piece. The default 12 agree with it to the quadrature
    // error of the default rule, ~1e-9 relative on the Monarch's loads (convergence study
    // in docs/equations/danaus-aero.md); 1e-7 leaves margin for the moment arms' kinks.
    let reference = model(96, Some(o));
    let coarse = model(12, Some(o));
    for side in [WingSide::Right, WingSide::Left] {
        let (thorax, wing) = states(side);
        let h = coarse.hinge_load(&thorax, &wing, &Vec3::zeros());
        let (rel, abs) = work_rates(&reference, &o, side);
        assert!(
            (h.hinge_power + rel).abs() < 1e-7 * rel.abs(),
            "{side:?}: hinge power {} vs -sum f.(Omega_i x p) = {}",
            h.hinge_power,
            -rel
        );
        let total = h.vehicle_power - h.hinge_power;
        assert!(
            (total - abs).abs() < 1e-7 * abs.abs().max(rel.abs()),
            "{side:?}: vehicle - hinge power {total} vs sum f.v(p) = {abs}"
        );
        // The chordwise points give the wing a moment about its span axis.
        assert!(h.moment.y.abs() > 1e-3 * h.moment.norm());
    }
}

#[test]
fn with_the_model_off_the_load_is_the_papers() {
    let off = model(12, None);
    let on = model(12, Some(ChordwiseOptions::default()));
    let (thorax, wing) = states(WingSide::Right);
    let paper = off.wing_load(&thorax, &wing, &Vec3::zeros());
    // The chordwise points move the forces along e1 only: the forces bitwise the same, the
    // moments the same but for their e2 (feathering) parts.
    let with = on.wing_load(&thorax, &wing, &Vec3::zeros());
    for (a, b) in [
        (with.force, paper.force),
        (with.lift, paper.lift),
        (with.drag, paper.drag),
        (with.rotational, paper.rotational),
        (with.added_mass, paper.added_mass),
        (with.rotational_drag, paper.rotational_drag),
    ] {
        assert_eq!(a, b);
    }
    for (a, b) in [
        (with.moment, paper.moment),
        (with.lift_moment, paper.lift_moment),
        (with.drag_moment, paper.drag_moment),
        (with.rotational_moment, paper.rotational_moment),
        (with.added_mass_moment, paper.added_mass_moment),
    ] {
        assert_eq!((a.x, a.z), (b.x, b.z));
    }
    assert!(with.moment.y != 0.0 && paper.moment.y == 0.0);
    let h = off.hinge_load(&thorax, &wing, &Vec3::zeros());
    // The same sums in another order: round-off, 1e-13 of the moment's size.
    assert!((h.moment - paper.moment).norm() < 1e-13 * paper.moment.norm());
    assert!((h.force - paper.force).norm() < 1e-13 * paper.force.norm());
    // No moment about the span axis in the paper's model (forces on e2 have no e2 moment).
    assert_eq!(h.moment.y, 0.0);
    // The default options serialise without a chordwise table.
    assert!(
        !toml::to_string(&AeroOptions::default())
            .unwrap()
            .contains("chordwise")
    );
}

#[test]
fn mirror_wings_need_the_same_hinge_power() {
    let m = model(12, Some(ChordwiseOptions::default()));
    let (tr, wr) = states(WingSide::Right);
    let (tl, wl) = states(WingSide::Left);
    let r = m.hinge_load(&tr, &wr, &Vec3::zeros());
    let l = m.hinge_load(&tl, &wl, &Vec3::zeros());
    // Round-off of sums of O(1) terms: 1e-12 relative.
    let tol = 1e-12 * r.moment.norm();
    assert!((r.moment.x + l.moment.x).abs() < tol);
    assert!((r.moment.y - l.moment.y).abs() < tol);
    assert!((r.moment.z + l.moment.z).abs() < tol);
    assert!((r.hinge_power - l.hinge_power).abs() < 1e-12 * r.hinge_power.abs());
    assert!((r.vehicle_power - l.vehicle_power).abs() < 1e-12 * r.vehicle_power.abs().max(1e-12));
}

#[test]
fn chordwise_options_read_from_toml_and_are_checked() {
    let o: AeroOptions = toml::from_str("[chordwise]\ncp_slope = 0.8\n").unwrap();
    let c = o.chordwise.unwrap();
    assert_eq!(
        (c.cp_offset, c.cp_slope, c.rotational_point),
        (0.05, 0.8, 0.25)
    );
    assert!(toml::from_str::<AeroOptions>("[chordwise]\ncp = 0.8\n").is_err());
    let bad = AeroOptions {
        chordwise: Some(ChordwiseOptions {
            cp_slope: 2.0,
            ..Default::default()
        }),
        ..Default::default()
    };
    assert!(bad.validate().is_err());
}
