//! Criterion benches of the minimum-power trim: one evaluation of the mean power and its
//! exact gradient (the variational equations with the power quadrature) beside the same
//! variational equations without it, and the whole minimum-power trim of (63) at the
//! recorded velocity with the frequency free (docs/control.md, "Cost").

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use danaus_control::sensitivity::power_augmented_len;
use danaus_control::{
    Cost, NP, Parameter, Params, PrescribedThorax, TrimSpec, Variational, power_sensitivities,
    sensitivities_with, trim_with_cost,
};
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

fn benches(c: &mut Criterion) {
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    let k = FlightKinematics::monarch_paper();
    let plant = PrescribedThorax::new(&body, &k);
    let free = vec![
        Parameter::StrokeAmplitude,
        Parameter::MeanStroke,
        Parameter::PitchOffset,
        Parameter::Frequency,
    ];
    let mut spec = TrimSpec::new(free, Vec3::new(1.30, 0.0, -0.38));
    let y0 = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
    // The columns the power trim integrates: its free parameters, central differences.
    let mut how = Variational::forward(&spec.free);
    how.forward = false;
    let mut group = c.benchmark_group("power");
    group.sample_size(10);
    group.bench_function("sensitivities_63_free_central", |b| {
        b.iter(|| {
            sensitivities_with::<_, 0, 6, 6, { 6 + 36 + 6 * NP }>(
                &plant,
                &y0,
                &Params::zeros(),
                &spec.integrator,
                spec.rhs_step,
                &how,
            )
            .unwrap()
        })
    });
    group.bench_function("power_gradient_63_free_central", |b| {
        b.iter(|| {
            power_sensitivities::<_, 0, 6, 6, { power_augmented_len(6, 6) }>(
                &plant,
                &y0,
                &Params::zeros(),
                &spec.integrator,
                spec.rhs_step,
                &how,
            )
            .unwrap()
        })
    });
    spec.cost = Cost::Power;
    group.measurement_time(Duration::from_secs(60));
    group.bench_function("trim_63_power", |b| {
        b.iter(|| {
            trim_with_cost::<_, 0, 6, 6, { 6 + 36 + 6 * NP }, { power_augmented_len(6, 6) }>(
                &plant,
                &y0,
                &Params::zeros(),
                &spec,
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(power, benches);
criterion_main!(power);
