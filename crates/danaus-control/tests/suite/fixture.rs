//! The shared setup of the trim tests (`trim`, `power`, `power_trim`, `steady`): the
//! Monarch body and kinematics, the start states of (63) and (62) at a velocity, the
//! forward free set, the hover bounds and the (62) integrator.

use danaus_control::{Bounds, Parameter, PrescribedThorax, PrescribedWings, TrimSpec};
use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

/// The recorded flight's mean velocity (trial 196 as the paper reports it): 1.30 m/s
/// forward, 0.38 m/s climb (NED, `z` down).
pub const RECORDED: Vec3 = Vec3::new(1.30, 0.0, -0.38);

/// The start velocity of the forward trims: near the recorded one.
pub const START_VELOCITY: Vec3 = Vec3::new(1.0, 0.0, -0.3);

/// The Monarch of Table 1 with the default dynamics options, and the authors' kinematics.
pub fn monarch() -> (Multibody, FlightKinematics) {
    (body(), FlightKinematics::monarch_paper())
}

/// The Monarch of Table 1 with the default dynamics options.
pub fn body() -> Multibody {
    Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap()
}

/// The (63) start `(x = 0, x_dot = v)`.
pub fn thorax_start(v: &Vec3) -> State<0, 6> {
    PrescribedThorax::state(&Vec3::zeros(), v)
}

/// The (62) start `(x = 0, R = R(0), x_dot = v, Omega = Omega(0))` on the kinematics'
/// thorax law at phase 0.
pub fn wings_start(k: &FlightKinematics, v: &Vec3) -> State<1, 9> {
    let th = k.thorax(0.0);
    PrescribedWings::state(&Vec3::zeros(), &th.attitude, v, &th.angular_velocity)
}

/// The free set of the forward trims: stroke amplitude, mean stroke, pitch offset.
pub fn forward_free() -> Vec<Parameter> {
    vec![
        Parameter::StrokeAmplitude,
        Parameter::MeanStroke,
        Parameter::PitchOffset,
    ]
}

/// The (62) trim integrator and tolerance of `docs/control.md` (rtol 1e-9, residual
/// 1e-7) on `spec`.
pub fn for_wings(mut spec: TrimSpec) -> TrimSpec {
    spec.integrator = IntegratorOptions::adaptive(1e-9, 1e-11);
    spec.tolerance = 1e-7;
    spec
}

/// The default bounds widened for the Monarch's hover (`docs/control.md`, hover): mean
/// stroke, pitch offset and stroke plane +-45 deg, the stroke amplitude down to -0.6.
pub fn hover_bounds() -> Bounds {
    let mut b = Bounds::default();
    for p in [
        Parameter::PitchOffset,
        Parameter::StrokePlane,
        Parameter::MeanStroke,
    ] {
        b.lower[p.index()] = -45f64.to_radians();
        b.upper[p.index()] = 45f64.to_radians();
    }
    b.lower[Parameter::StrokeAmplitude.index()] = -0.6;
    b
}

/// A path under the repository's `data/`.
pub fn data(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(path)
}

/// A periodic orbit has zero mean acceleration, so its mean aerodynamic force `force`
/// (F_I, NED) is `-m g e3` with `weight = m g`, whatever the commanded mean velocity.
/// Bound: 1e-4 of the weight (the dense-output samples carry the interpolant error, ~1e-7
/// relative at rtol 1e-10, see danaus_analysis::shooting, and a periodicity residual of
/// 1e-8 m/s changes the momentum by m 1e-8 / T: 1e-4 covers both tenfold) plus the
/// trapezoid rule's quadrature estimate `quadrature`.
pub fn assert_balances_weight(name: &str, force: &Vec3, weight: f64, quadrature: f64) {
    eprintln!(
        "{name}: mean aerodynamic force {force:?} (quadrature {quadrature:.1e}), weight {weight}"
    );
    let bound = 1e-4 * weight + quadrature;
    assert!(
        (force.z + weight).abs() < bound,
        "{name}: {} vs {}",
        force.z,
        -weight
    );
    assert!(
        force.x.abs() < bound && force.y.abs() < bound,
        "{name}: {force:?}"
    );
}

/// A trim checked independently of the residual its iteration stopped on: the trimmed
/// wingbeat flown again with an integrator a hundred times tighter than the trim's ends
/// where it starts (everything but the position) and moves at the commanded mean
/// velocity. Bound: the trim's tolerance plus the trim integrator's own error over one
/// wingbeat, a few hundred `rtol` at most (`docs/control.md`, the staged integrator), so
/// `1e3 rtol`.
pub fn assert_reflown_periodic<P: danaus_control::Plant<K, M>, const K: usize, const M: usize>(
    name: &str,
    plant: &P,
    t: &danaus_control::Trim<K, M>,
    spec: &TrimSpec,
) {
    let tight =
        IntegratorOptions::adaptive(spec.integrator.rtol / 100.0, spec.integrator.atol / 100.0);
    let end = danaus_control::flow(plant, &t.start, &t.params, &tight).unwrap();
    let d = danaus_control::sensitivity::difference(&t.start, &end);
    let periodic = d.rows(3, d.len() - 3).norm();
    let period = plant.period(&t.params);
    let x = |y: &State<K, M>| Vec3::new(y.vector[0], y.vector[1], y.vector[2]);
    let mean = (x(&end) - x(&t.start)) / period;
    let bound = spec.tolerance + 1e3 * spec.integrator.rtol;
    eprintln!(
        "{name}: reflown periodicity {periodic:.2e}, mean velocity {mean:?}, bound {bound:.1e}"
    );
    assert!(periodic < bound, "{name}: periodicity {periodic:.3e}");
    assert!(
        (mean - spec.velocity).norm() < bound,
        "{name}: mean velocity {mean:?}"
    );
}
