//! The two added-mass forms: Sane-Dickinson's `-m_a (dU_n/dt) n` and the impulse rate
//! `-d(m_a U_n n)/dt`. The impulse form, a time derivative of a periodic quantity, has a
//! zero mean over any period in the inertial frame; the Sane-Dickinson form does not when
//! the normal turns.

use danaus_aero::{
    AddedMassForm, AeroOptions, QuasiSteadyModel, ThoraxState, VelocityModel, WingState,
};
use danaus_lie::{Vec3, WingAngles, WingSide, wing};
use proptest::prelude::*;

use super::common::*;

/// A periodic angle `c0 + sum_h (a_h cos h w t + b_h sin h w t)` (two harmonics) with its
/// exact first and second derivatives.
#[derive(Clone, Copy, Debug)]
struct Periodic {
    c0: f64,
    a: [f64; 2],
    b: [f64; 2],
}

impl Periodic {
    fn eval(&self, w: f64, t: f64) -> [f64; 3] {
        let mut out = [self.c0, 0.0, 0.0];
        for h in 0..2 {
            let k = (h + 1) as f64 * w;
            let (s, c) = (k * t).sin_cos();
            out[0] += self.a[h] * c + self.b[h] * s;
            out[1] += k * (-self.a[h] * s + self.b[h] * c);
            out[2] += -k * k * (self.a[h] * c + self.b[h] * s);
        }
        out
    }
}

fn periodic(amplitude: f64) -> impl Strategy<Value = Periodic> {
    let c = -amplitude..amplitude;
    (c.clone(), [c.clone(), c.clone()], [c.clone(), c]).prop_map(|(c0, a, b)| Periodic { c0, a, b })
}

/// Three periodic angles evaluated as (value, rate, acceleration) Euler-angle triples.
fn angles(p: &[Periodic; 3], w: f64, t: f64) -> [WingAngles; 3] {
    let v = p.map(|q| q.eval(w, t));
    [0, 1, 2].map(|d| WingAngles::new(v[0][d], v[1][d], v[2][d]))
}

/// A periodic flight: the thorax attitude from the 1-3-2 map of eq. (3) with beta = 0 (its
/// body angular velocity from eq. 5), a periodic thorax velocity, the wing from eqs.
/// (3)/(5); all at angular frequency `w`.
#[derive(Clone, Debug)]
struct Motion {
    body: [Periodic; 3],
    wing: [Periodic; 3],
    v0: [f64; 3],
    v1: [f64; 3],
}

impl Motion {
    fn state(&self, side: WingSide, w: f64, t: f64) -> (ThoraxState, WingState) {
        let b = angles(&self.body, w, t);
        let (s, c) = (w * t).sin_cos();
        let thorax = ThoraxState {
            attitude: wing::attitude(WingSide::Right, 0.0, &b[0]),
            angular_velocity: wing::angular_velocity(WingSide::Right, &b[0], &b[1]),
            angular_acceleration: wing::angular_acceleration(WingSide::Right, &b[0], &b[1], &b[2]),
            velocity: Vec3::from(self.v0) + Vec3::from(self.v1) * s,
            acceleration: Vec3::from(self.v1) * (w * c),
        };
        let a = angles(&self.wing, w, t);
        let wing_state = WingState {
            side,
            root: Vec3::new(
                0.0,
                if side == WingSide::Right {
                    0.003
                } else {
                    -0.003
                },
                0.0,
            ),
            attitude: wing::attitude(side, 0.44, &a[0]),
            angular_velocity: wing::angular_velocity(side, &a[0], &a[1]),
            angular_acceleration: wing::angular_acceleration(side, &a[0], &a[1], &a[2]),
        };
        (thorax, wing_state)
    }
}

fn motion() -> impl Strategy<Value = Motion> {
    (
        [periodic(0.3), periodic(0.3), periodic(0.3)],
        // Flapping up to ~+-1.5 rad, pitch, deviation kept below the eq. (5) singularity.
        [periodic(0.75), periodic(0.5), periodic(0.2)],
        [-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64],
        [-0.5..0.5f64, -0.5..0.5f64, -0.5..0.5f64],
    )
        .prop_map(|(body, wing, v0, v1)| Motion { body, wing, v0, v1 })
}

/// The added-mass force in F_I, `R Q F`, averaged over one period by the `n`-point
/// trapezoid rule (spectrally accurate for a smooth periodic integrand), and the largest
/// magnitude met.
fn cycle_mean(
    model: &QuasiSteadyModel,
    m: &Motion,
    side: WingSide,
    w: f64,
    n: usize,
) -> (Vec3, f64) {
    let period = std::f64::consts::TAU / w;
    let mut sum = Vec3::zeros();
    let mut peak = 0.0f64;
    for k in 0..n {
        let t = period * k as f64 / n as f64;
        let (thorax, wing) = m.state(side, w, t);
        let load = model.wing_load(&thorax, &wing, &Vec3::new(0.3, 0.0, 0.1));
        let f: Vec3 = thorax.attitude * (wing.attitude * load.added_mass);
        peak = peak.max(f.norm());
        sum += f;
    }
    (sum / n as f64, peak)
}

fn added_mass_model(form: AddedMassForm, velocity: VelocityModel) -> QuasiSteadyModel {
    let options = AeroOptions {
        added_mass: true,
        added_mass_form: form,
        velocity,
        ..AeroOptions::default()
    };
    QuasiSteadyModel::new(&monarch_wing(), RHO, options).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn impulse_form_averages_to_zero_over_any_period(
        m in motion(),
        right in any::<bool>(),
        printed in any::<bool>(),
    ) {
        let side = if right { WingSide::Right } else { WingSide::Left };
        let velocity = if printed { VelocityModel::FullAsPrinted } else { VelocityModel::Full };
        let model = added_mass_model(AddedMassForm::Impulse, velocity);
        // 10 Hz wingbeat; 256 samples resolve the harmonics of these angle laws (the
        // composed trigonometric functions decay geometrically, well below 1e-10 by 128).
        let (mean, peak) = cycle_mean(&model, &m, side, std::f64::consts::TAU * 10.0, 256);
        prop_assert!(peak > 0.0);
        // Zero up to the trapezoid rule's aliasing and round-off: 1e-9 of the peak.
        prop_assert!(mean.norm() <= 1e-9 * peak, "mean {} of peak {}", mean.norm(), peak);
    }
}

#[test]
fn sane_dickinson_form_has_a_mean_where_the_normal_turns() {
    // A wing flapping at 10 Hz with pitch in quadrature: the Sane-Dickinson form's cycle
    // mean is a sizeable fraction of its peak, the impulse form's vanishes; both share
    // the e3 part, so their difference is exactly the -m_a U_n W x e3 term.
    let zero = Periodic {
        c0: 0.0,
        a: [0.0; 2],
        b: [0.0; 2],
    };
    let m = Motion {
        body: [zero; 3],
        wing: [
            Periodic {
                c0: 0.0,
                a: [1.0, 0.0],
                b: [0.0, 0.0],
            },
            Periodic {
                c0: 0.2,
                a: [0.0, 0.0],
                b: [0.6, 0.0],
            },
            zero,
        ],
        v0: [1.0, 0.0, 0.0],
        v1: [0.0; 3],
    };
    let w = std::f64::consts::TAU * 10.0;
    let sd = added_mass_model(AddedMassForm::SaneDickinson, VelocityModel::Full);
    let im = added_mass_model(AddedMassForm::Impulse, VelocityModel::Full);
    let (mean_sd, peak_sd) = cycle_mean(&sd, &m, WingSide::Right, w, 256);
    let (mean_im, peak_im) = cycle_mean(&im, &m, WingSide::Right, w, 256);
    assert!(mean_im.norm() <= 1e-9 * peak_im);
    assert!(
        mean_sd.norm() > 1e-2 * peak_sd,
        "{} of {peak_sd}",
        mean_sd.norm()
    );
    // The difference, element by element, is the rotational term and -m_a V_m (W x e3) in
    // the wing frame, V_m = U_n - x_m W_2 the normal velocity at mid-chord x_m e1.
    let (thorax, wing_state) = m.state(WingSide::Right, w, 0.013);
    let (a, b) = (
        sd.spanwise(&thorax, &wing_state, &Vec3::zeros()),
        im.spanwise(&thorax, &wing_state, &Vec3::zeros()),
    );
    let field =
        danaus_aero::ChordVelocity::new(&thorax, &wing_state, &Vec3::zeros(), VelocityModel::Full);
    let frame = field.frame_rate;
    let planform = monarch_wing();
    for (ea, eb) in a.elements.iter().zip(&b.elements) {
        let m_a = 0.25 * std::f64::consts::PI * RHO * ea.chord * ea.chord;
        let x_m = planform.leading_edge(ea.r) - 0.5 * ea.chord;
        let v_m = ea.velocity.z - x_m * frame.y;
        let want = -m_a * v_m * frame.cross(&Vec3::z())
            + m_a * x_m * field.frame_acceleration.y * Vec3::z();
        assert!(close(
            &(eb.added_mass - ea.added_mass),
            &want,
            1e-14 * want.norm().max(1e-300)
        ));
    }
}
