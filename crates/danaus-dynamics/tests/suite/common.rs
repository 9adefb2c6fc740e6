//! Shared helpers of the integration tests: mass models built from explicit point sets,
//! random configurations and velocities.
#![allow(dead_code)]

use danaus_dynamics::config::{Configuration, Velocity};
use danaus_dynamics::mass::{MassModel, RigidLink};
use danaus_lie::so3::{exp, hat};
use danaus_lie::{Mat3, Vec3};
use danaus_test_support::Rng;

/// A rigid body as a finite set of point masses `(position in the body frame, mass)`.
#[derive(Clone, Debug)]
pub struct PointSet {
    pub points: Vec<(Vec3, f64)>,
}

impl PointSet {
    pub fn mass(&self) -> f64 {
        self.points.iter().map(|p| p.1).sum()
    }
    pub fn centre(&self) -> Vec3 {
        self.points.iter().map(|(p, m)| p * *m).sum::<Vec3>() / self.mass()
    }
    /// `int hat(nu)^T hat(nu) dm` about the frame origin (eq. 44).
    pub fn inertia(&self) -> Mat3 {
        self.points
            .iter()
            .map(|(p, m)| hat(p).transpose() * hat(p) * *m)
            .sum()
    }
    /// The hinged-body description of this point set with its joint at `joint` (F_B).
    pub fn link(&self, joint: Vec3) -> RigidLink {
        RigidLink {
            mass: self.mass(),
            joint,
            centre_of_mass: self.centre(),
            inertia: self.inertia(),
        }
    }
    pub fn mirrored_y(&self) -> PointSet {
        PointSet {
            points: self
                .points
                .iter()
                .map(|(p, m)| (Vec3::new(p.x, -p.y, p.z), *m))
                .collect(),
        }
    }
    pub fn shifted(&self, d: Vec3) -> PointSet {
        PointSet {
            points: self.points.iter().map(|(p, m)| (p + d, *m)).collect(),
        }
    }
}

/// The Monarch right-wing plate sampled on an `n_span x n_chord` midpoint grid between the
/// planform's trailing and leading edge (danaus-morphology), total mass `mass`: elements at
/// `(x, y, 0)` in F_R.
pub fn plate_wing(mass: f64, n_span: usize, n_chord: usize) -> PointSet {
    let insect = danaus_morphology::Insect::monarch();
    let wing = insect.wing();
    let span = wing.span();
    let dy = span / n_span as f64;
    let mut pts = Vec::new();
    let mut area = 0.0;
    for i in 0..n_span {
        let y = (i as f64 + 0.5) * dy;
        let (le, te) = (wing.leading_edge(y), wing.trailing_edge(y));
        let dx = (le - te) / n_chord as f64;
        for k in 0..n_chord {
            let x = te + (k as f64 + 0.5) * dx;
            pts.push((Vec3::new(x, y, 0.0), dx * dy));
            area += dx * dy;
        }
    }
    for p in pts.iter_mut() {
        p.1 *= mass / area;
    }
    PointSet { points: pts }
}

/// A solid cylinder of length `h` and diameter `w` along the body x axis, from `x0` to
/// `x0 + h` (or `x0 - h` when `h < 0`), sampled on a polar midpoint grid.
pub fn cylinder(
    mass: f64,
    x0: f64,
    h: f64,
    w: f64,
    n_len: usize,
    n_rad: usize,
    n_ang: usize,
) -> PointSet {
    let mut pts = Vec::new();
    let rmax = 0.5 * w;
    for i in 0..n_len {
        let x = x0 + (i as f64 + 0.5) / n_len as f64 * h;
        for j in 0..n_rad {
            let r = (j as f64 + 0.5) / n_rad as f64 * rmax;
            for k in 0..n_ang {
                let a = (k as f64 + 0.5) / n_ang as f64 * std::f64::consts::TAU;
                pts.push((Vec3::new(x, r * a.cos(), r * a.sin()), r));
            }
        }
    }
    let s: f64 = pts.iter().map(|p| p.1).sum();
    for p in pts.iter_mut() {
        p.1 *= mass / s;
    }
    PointSet { points: pts }
}

/// The point sets of a Monarch-like butterfly (Table 1 masses and sizes) and the mass
/// model whose inertias are the exact moments of those same point sets.
pub struct SampledButterfly {
    pub thorax: PointSet,
    pub right: PointSet,
    pub left: PointSet,
    pub abdomen: PointSet,
    pub model: MassModel,
}

pub fn sampled_butterfly() -> SampledButterfly {
    let (m_b, h_b, w_b) = (1.485e-4, 1.463e-2, 5.680e-3);
    let (m_a, h_a, w_a) = (1.092e-4, 1.738e-2, 3.710e-3);
    let m_r = 2.51e-5;
    let thorax = cylinder(m_b, -0.5 * h_b, h_b, w_b, 9, 4, 8);
    let c = thorax.centre();
    let thorax = thorax.shifted(-c);
    let right = plate_wing(m_r, 40, 8);
    let left = right.mirrored_y();
    let abdomen = cylinder(m_a, 0.0, -h_a, w_a, 9, 3, 7);
    let model = MassModel {
        thorax_mass: thorax.mass(),
        thorax_inertia: thorax.inertia(),
        right_wing: right.link(Vec3::new(0.0, 0.5 * w_b, 0.0)),
        left_wing: left.link(Vec3::new(0.0, -0.5 * w_b, 0.0)),
        abdomen: abdomen.link(Vec3::new(-0.5 * h_b, 0.0, 0.0)),
        gravity: 9.81,
    };
    SampledButterfly {
        thorax,
        right,
        left,
        abdomen,
        model,
    }
}

pub fn rng(seed: u64) -> Rng {
    Rng::new(seed)
}

pub fn random_vec(rng: &mut Rng, scale: f64) -> Vec3 {
    rng.vec3(scale)
}

pub fn random_rotation(rng: &mut Rng) -> Mat3 {
    exp(&random_vec(rng, 2.0))
}

pub fn random_configuration(rng: &mut Rng) -> Configuration {
    Configuration {
        x: random_vec(rng, 0.1),
        r: random_rotation(rng),
        q: [
            random_rotation(rng),
            random_rotation(rng),
            random_rotation(rng),
        ],
    }
}

pub fn random_velocity(rng: &mut Rng) -> Velocity {
    Velocity {
        x_dot: random_vec(rng, 1.0),
        omega: random_vec(rng, 10.0),
        omega_links: [
            random_vec(rng, 60.0),
            random_vec(rng, 60.0),
            random_vec(rng, 5.0),
        ],
    }
}

/// A random O(1) mass model (random point clouds) for derivative checks.
pub fn random_mass_model(rng: &mut Rng) -> MassModel {
    let mut cloud = |n: usize| PointSet {
        points: (0..n)
            .map(|_| (random_vec(rng, 1.0), rng.uniform(0.1, 1.0)))
            .collect(),
    };
    let thorax = cloud(6);
    let c = thorax.centre();
    let thorax = thorax.shifted(-c);
    let r = cloud(5);
    let l = cloud(5);
    let a = cloud(4);
    MassModel {
        thorax_mass: thorax.mass(),
        thorax_inertia: thorax.inertia(),
        right_wing: r.link(random_vec(rng, 1.0)),
        left_wing: l.link(random_vec(rng, 1.0)),
        abdomen: a.link(random_vec(rng, 1.0)),
        gravity: 9.81,
    }
}
