//! Micro-benchmarks of the hot maps: exp, log, the inverse right Jacobian, and the wing
//! attitude with its angular velocity (eqs. 3 and 5), evaluated once per wing per
//! right-hand-side call by the dynamics.

use criterion::{Criterion, criterion_group, criterion_main};
use danaus_lie::{Vec3, WingAngles, WingSide, so3, wing};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let w = Vec3::new(0.3, -1.1, 0.7);
    let w_small = Vec3::new(1e-5, -2e-5, 3e-6);
    let r = so3::exp(&w);
    let r_near_pi = so3::exp(&(Vec3::new(0.48, -0.6, 0.64) * 3.1));
    c.bench_function("so3::exp", |b| b.iter(|| so3::exp(black_box(&w))));
    c.bench_function("so3::exp (tiny angle)", |b| {
        b.iter(|| so3::exp(black_box(&w_small)))
    });
    c.bench_function("so3::log", |b| b.iter(|| so3::log(black_box(&r))));
    c.bench_function("so3::log (near pi)", |b| {
        b.iter(|| so3::log(black_box(&r_near_pi)))
    });
    c.bench_function("so3::right_jacobian_inverse", |b| {
        b.iter(|| so3::right_jacobian_inverse(black_box(&w)))
    });
    let angles = WingAngles::new(1.0, 0.4, -0.05);
    let rates = WingAngles::new(-6.0, 30.0, 2.0);
    let beta = 0.44;
    c.bench_function("wing attitude + angular velocity", |b| {
        b.iter(|| {
            let a = black_box(&angles);
            let q = wing::attitude(WingSide::Right, black_box(beta), a);
            let omega = wing::angular_velocity(WingSide::Right, a, black_box(&rates));
            (q, omega)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
