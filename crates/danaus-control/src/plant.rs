//! The free models as functions of the state AND the parameters: the right-hand sides of
//! (62) (prescribed wings and abdomen, free thorax) and (63) (prescribed thorax attitude
//! too, free position) at any `p`, on a borrowed [`Multibody`], so that no evaluation
//! clones the body: thin wrappers over the dynamics' models ([`PrescribedWingsModel`],
//! [`PrescribedThoraxModel`]) built per `p` on the borrowed body. This is the one module
//! that names the dynamics' model types.

use danaus_dynamics::integrate::{LieOde, RhsError, State, Tangent};
use danaus_dynamics::{
    DynamicsError, Evaluation, Model, ModelKind, Multibody, PrescribedThoraxModel,
    PrescribedWingsModel,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Mat3, Vec3};

use crate::params::{Modulated, Params};

pub mod full;

pub use full::{FullModelAt, FullPlant, JointMeans};

/// A free model whose right-hand side depends on the state and on the parameters.
/// The state's vector part starts with the position `x` (components 0..3), on which
/// nothing depends.
pub trait Plant<const K: usize, const M: usize>: Sync {
    /// The whole vehicle state at `(t, y)` with the kinematics modulated by `p`.
    ///
    /// # Errors
    /// Non-finite or invalid state, singular mass matrix.
    fn evaluate(&self, t: f64, y: &State<K, M>, p: &Params) -> Result<Evaluation, DynamicsError>;

    /// The right-hand side `y_dot = f(t, y, p)`.
    ///
    /// # Errors
    /// As [`Plant::evaluate`].
    fn rhs(&self, t: f64, y: &State<K, M>, p: &Params) -> Result<Tangent<K, M>, RhsError>;

    /// The unmodulated kinematics (`p = 0`).
    fn kinematics(&self) -> &FlightKinematics;

    /// The multibody model.
    fn multibody(&self) -> &Multibody;

    /// Which model this is.
    fn model(&self) -> ModelKind;

    /// The wingbeat period at `p`.
    fn period(&self, p: &Params) -> f64 {
        Modulated::new(self.kinematics(), *p).period()
    }
}

/// The plant at fixed parameters: a [`LieOde`] for the integrators.
pub struct AtParams<'a, P: ?Sized> {
    /// The plant.
    pub plant: &'a P,
    /// The parameters.
    pub p: Params,
}

impl<P: Plant<K, M> + ?Sized, const K: usize, const M: usize> LieOde<K, M> for AtParams<'_, P> {
    #[inline]
    fn eval(&self, t: f64, y: &State<K, M>) -> Result<Tangent<K, M>, RhsError> {
        self.plant.rhs(t, y, &self.p)
    }
}

/// Model (62) on a borrowed body: state `(R; x, x_dot, Omega)`, `K = 1`, `M = 9`. A thin
/// wrapper: at each `p` it is the dynamics' [`PrescribedWingsModel`] of the borrowed body
/// with the joints following [`Modulated`] (both cheap to build, nothing cloned).
#[derive(Debug, Clone, Copy)]
pub struct PrescribedWings<'a> {
    body: &'a Multibody,
    base: &'a FlightKinematics,
}

impl<'a> PrescribedWings<'a> {
    /// The model of `body` flying `base` modulated by the parameters.
    pub fn new(body: &'a Multibody, base: &'a FlightKinematics) -> Self {
        Self { body, base }
    }

    /// The state `(R; x, x_dot, Omega)`.
    pub fn state(x: &Vec3, r: &Mat3, x_dot: &Vec3, omega: &Vec3) -> State<1, 9> {
        PrescribedWingsModel::<FlightKinematics>::state(x, r, x_dot, omega)
    }

    /// The dynamics' model (62) at `p`.
    pub fn at(&self, p: &Params) -> PrescribedWingsModel<Modulated<'a>, &'a Multibody> {
        PrescribedWingsModel::new(self.body, Modulated::new(self.base, *p))
    }
}

impl Plant<1, 9> for PrescribedWings<'_> {
    fn evaluate(&self, t: f64, y: &State<1, 9>, p: &Params) -> Result<Evaluation, DynamicsError> {
        self.at(p).evaluate(t, y)
    }

    #[inline]
    fn rhs(&self, t: f64, y: &State<1, 9>, p: &Params) -> Result<Tangent<1, 9>, RhsError> {
        self.at(p).eval(t, y)
    }

    fn kinematics(&self) -> &FlightKinematics {
        self.base
    }

    fn multibody(&self) -> &Multibody {
        self.body
    }

    fn model(&self) -> ModelKind {
        ModelKind::PrescribedWings
    }
}

/// Model (63) on a borrowed body: state `(x, x_dot)`, `K = 0`, `M = 6`; the thorax
/// attitude follows the (time-scaled) thorax pitch law. A thin wrapper over the dynamics'
/// [`PrescribedThoraxModel`] of the borrowed body with joints and thorax following
/// [`Modulated`].
#[derive(Debug, Clone, Copy)]
pub struct PrescribedThorax<'a> {
    body: &'a Multibody,
    base: &'a FlightKinematics,
}

impl<'a> PrescribedThorax<'a> {
    /// The model of `body` flying `base` modulated by the parameters.
    pub fn new(body: &'a Multibody, base: &'a FlightKinematics) -> Self {
        Self { body, base }
    }

    /// The state `(x, x_dot)`.
    pub fn state(x: &Vec3, x_dot: &Vec3) -> State<0, 6> {
        PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(x, x_dot)
    }

    /// The dynamics' model (63) at `p`.
    pub fn at(
        &self,
        p: &Params,
    ) -> PrescribedThoraxModel<Modulated<'a>, Modulated<'a>, &'a Multibody> {
        let k = Modulated::new(self.base, *p);
        PrescribedThoraxModel::new(self.body, k, k)
    }
}

impl Plant<0, 6> for PrescribedThorax<'_> {
    fn evaluate(&self, t: f64, y: &State<0, 6>, p: &Params) -> Result<Evaluation, DynamicsError> {
        self.at(p).evaluate(t, y)
    }

    #[inline]
    fn rhs(&self, t: f64, y: &State<0, 6>, p: &Params) -> Result<Tangent<0, 6>, RhsError> {
        self.at(p).eval(t, y)
    }

    fn kinematics(&self) -> &FlightKinematics {
        self.base
    }

    fn multibody(&self) -> &Multibody {
        self.body
    }

    fn model(&self) -> ModelKind {
        ModelKind::PrescribedThorax
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use danaus_dynamics::DynamicsOptions;
    use danaus_morphology::Insect;

    /// At `p = 0` the borrowed-body right-hand sides are the dynamics' models bit for bit.
    #[test]
    fn zero_parameters_reproduce_the_dynamics_models() {
        let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
        let k = FlightKinematics::monarch_paper();
        let p = Params::zeros();
        let wings = PrescribedWings::new(&body, &k);
        let reference = PrescribedWingsModel::new(body.clone(), k.clone());
        let y = PrescribedWings::state(
            &Vec3::new(0.1, 0.0, 0.2),
            &danaus_lie::so3::exp(&Vec3::new(0.1, 0.3, -0.2)),
            &Vec3::new(1.0, 0.1, -0.3),
            &Vec3::new(0.5, -2.0, 1.0),
        );
        for t in [0.0, 0.013, 0.05] {
            let a = wings.rhs(t, &y, &p).unwrap();
            let b = reference.eval(t, &y).unwrap();
            assert_eq!(a.vector, b.vector);
            assert_eq!(a.rotations, b.rotations);
        }
        let thorax = PrescribedThorax::new(&body, &k);
        let reference = PrescribedThoraxModel::new(body.clone(), k.clone(), k.clone());
        let y = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
        for t in [0.0, 0.013, 0.05] {
            assert_eq!(
                thorax.rhs(t, &y, &p).unwrap().vector,
                reference.eval(t, &y).unwrap().vector
            );
        }
    }
}
