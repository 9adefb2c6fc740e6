//! The minimum-power trim: feasible, first-order optimal (the projected power gradient
//! vanishes), no more power than the minimum-change trim of the same spec, and a local
//! minimum along the constraint manifold (perturbed feasible trims need more power).

use danaus_control::sensitivity::power_augmented_len;
use danaus_control::{
    Cost, NP, Parameter, Params, PrescribedThorax, Trim, TrimSpec, trim_with_cost,
};

use super::fixture::{RECORDED, START_VELOCITY, forward_free, monarch, thorax_start};

const MA: usize = 6 + 36 + 6 * NP;
const MQ: usize = power_augmented_len(6, 6);

fn trim63(
    plant: &PrescribedThorax<'_>,
    y0: &danaus_dynamics::integrate::State<0, 6>,
    p: &Params,
    spec: &TrimSpec,
) -> Trim<0, 6> {
    trim_with_cost::<_, 0, 6, 6, MA, MQ>(plant, y0, p, spec).unwrap()
}

/// (63) at the recorded velocity with the forward free set and the frequency: seven
/// unknowns, six conditions, a one-dimensional manifold of trims.
fn spec() -> TrimSpec {
    let mut free = forward_free();
    free.push(Parameter::Frequency);
    TrimSpec::new(free, RECORDED)
}

#[test]
fn minimum_power_trim_of_the_prescribed_thorax_model_is_a_constrained_local_minimum() {
    let (body, k) = monarch();
    let plant = PrescribedThorax::new(&body, &k);
    let y0 = thorax_start(&START_VELOCITY);
    let mut spec = spec();
    let change = trim63(&plant, &y0, &Params::zeros(), &spec);
    spec.cost = Cost::Power;
    let power = trim63(&plant, &y0, &Params::zeros(), &spec);
    let (oc, op) = (change.optimality.unwrap(), power.optimality.unwrap());
    eprintln!(
        "change: P {:.6e} W, kkt {:.2e}, {} it, {:.2} s, p {:?}",
        oc.mean_power,
        oc.projected_gradient,
        change.iterations,
        change.wall_time_s,
        change.params.as_slice()
    );
    eprintln!(
        "power: P {:.6e} W (ratio {:.4}), kkt {:.2e}, residual {:.1e}, {} outer / {} it, {:.2} s, p {:?}",
        op.mean_power,
        op.mean_power / oc.mean_power,
        op.projected_gradient,
        power.residual,
        op.outer_iterations,
        power.iterations,
        power.wall_time_s,
        power.params.as_slice()
    );
    // Feasible: a whole wingbeat flown again returns to the start.
    super::fixture::assert_reflown_periodic("power trim", &plant, &power, &spec);
    // First-order optimal, and no worse than the minimum-change trim.
    assert!(op.projected_gradient <= spec.kkt_tolerance);
    assert!(op.mean_power <= oc.mean_power);
    // Along the manifold: fix one free parameter at its optimum +- eps (inward only on a
    // bound) and trim the others (a square system): a feasible neighbour. The power may
    // not fall below the optimum by more than the noise of a trimmed power: the residual
    // tolerance times |dP/du|, which is below |P| per 0.1 unit (the power changes by less
    // than itself over 0.1 m/s or a tenth of a bound interval), plus the integration
    // floor 100 rtol |P|.
    let noise = (spec.tolerance / 0.1 + 100.0 * spec.integrator.rtol) * op.mean_power;
    for (c, q) in spec.free.iter().enumerate() {
        let i = q.index();
        let (lo, hi) = (spec.bounds.lower[i], spec.bounds.upper[i]);
        let eps = 0.02 * (hi - lo);
        let mut fixed = spec.clone();
        fixed.cost = Cost::Change;
        fixed.free.remove(c);
        let mut sides = Vec::new();
        for sign in [-1.0, 1.0] {
            let v = power.params[i] + sign * eps;
            if v < lo || v > hi {
                continue;
            }
            let mut guess = power.params;
            guess[i] = v;
            let t = trim63(&plant, &power.start, &guess, &fixed);
            let pq = t.optimality.unwrap().mean_power;
            eprintln!("{q} {:+.4}: P {pq:.9e} (optimum {:.9e})", v, op.mean_power);
            assert!(
                pq >= op.mean_power - noise,
                "{q} at {v}: {pq} below the optimum"
            );
            sides.push(pq);
        }
        if let [minus, plus] = sides[..] {
            // Interior: the curvature term dominates the first-order one.
            let curvature = minus + plus - 2.0 * op.mean_power;
            assert!((plus - minus).abs() < curvature, "{q}: {minus} {plus}");
        }
    }
}
