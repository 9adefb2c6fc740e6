//! The dynamic inflow state (Pitt & Peters 1981): the induced velocity as a first-order
//! state with the apparent mass of the disc.

use danaus_lie::Vec3;

use super::ActuatorDisc;

/// The uniform dynamic-inflow model of rotorcraft flight dynamics (Pitt & Peters 1981,
/// Vertica 5; Peters & HaQuang 1988): the air mass the disc moves has inertia, so the
/// induced velocity `v_i` is a state,
///
/// `m_a dv_i/dt = -F - 2 rho A |V + v_i| v_i`, `m_a = (8/3) rho R^3`,
///
/// whose fixed point is the momentum balance of [`super::momentum_inflow`]
/// (`2 rho A |V + v_i| v_i = -F`). `m_a` is the apparent mass of an impermeable circular
/// disc of radius `R` moving normal to itself (Lamb 1932, art. 108; Tuckerman 1925), the
/// Pitt-Peters value `8 / (3 pi)` in the units `rho pi R^3`; a non-circular disc (the two
/// sectors of [`ActuatorDisc::swept`]) uses the radius of the circle of equal area,
/// [`ActuatorDisc::equivalent_radius`], a choice of this crate. The same apparent mass is
/// used for every direction of `v_i`, so the relaxation is isotropic in the frame.
/// Allocation free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicInflow {
    /// The disc.
    pub disc: ActuatorDisc,
}

impl DynamicInflow {
    /// The dynamic inflow of `disc`.
    pub fn new(disc: ActuatorDisc) -> Self {
        Self { disc }
    }

    /// The apparent mass `m_a = (8/3) rho R^3` (kg) in air of density `rho`, `R` the
    /// equal-area radius.
    pub fn apparent_mass(&self, rho: f64) -> f64 {
        8.0 / 3.0 * rho * self.disc.equivalent_radius().powi(3)
    }

    /// The right-hand side `dv_i/dt` (m/s^2) of the inflow state at `v_i`, for the mean
    /// force on the insect `force` (N), the free stream at the disc `air_velocity` (m/s,
    /// wind minus body velocity) and the density `rho`. In vacuum (`rho = 0`, where the
    /// force vanishes too) the state relaxes to zero with the air-free rate
    /// `-2 A |V + v_i| v_i / ((8/3) R^3)`.
    pub fn rate(&self, v_i: &Vec3, force: &Vec3, air_velocity: &Vec3, rho: f64) -> Vec3 {
        let r = self.disc.equivalent_radius();
        let per_density = if rho > 0.0 {
            force / rho
        } else {
            Vec3::zeros()
        };
        let through = (air_velocity + v_i).norm();
        (-per_density - 2.0 * self.disc.area * through * v_i) / (8.0 / 3.0 * r * r * r)
    }

    /// The time constant (s) of the linearised inflow equation along the force at a
    /// solution of magnitude `v` (m/s): `tau = m_a / h'(v)` with
    /// `h'(v) = 2 rho A (g + v (v - a) / g)`, `g = |V + v_i|`, `a = V . F / |F|`. In hover
    /// `tau = m_a / (4 rho A v_h) = 2 R / (3 pi v_h)` for a circular disc. Infinite when
    /// the slope vanishes (no force, vacuum).
    pub fn time_constant(&self, v: f64, force: &Vec3, air_velocity: &Vec3, rho: f64) -> f64 {
        let t = force.norm();
        if t == 0.0 || rho <= 0.0 {
            return f64::INFINITY;
        }
        let along = force / t;
        let a = air_velocity.dot(&along);
        let g = (air_velocity - v * along).norm();
        let slope = 2.0 * rho * self.disc.area * (g + if g > 0.0 { v * (v - a) / g } else { 0.0 });
        if slope > 0.0 {
            self.apparent_mass(rho) / slope
        } else {
            f64::INFINITY
        }
    }

    /// The inflow `duration` seconds after `v_i` with the force `force` and the free
    /// stream `air_velocity` held (e.g. at their means over a wingbeat): the state
    /// equation [`Self::rate`] integrated by the classical Runge-Kutta method in `steps`
    /// equal steps (at least 1). With `duration` many time constants it is the momentum
    /// solution of that force. Allocation free.
    pub fn advance(
        &self,
        v_i: &Vec3,
        force: &Vec3,
        air_velocity: &Vec3,
        rho: f64,
        duration: f64,
        steps: usize,
    ) -> Vec3 {
        let n = steps.max(1);
        let h = duration / n as f64;
        let f = |w: &Vec3| self.rate(w, force, air_velocity, rho);
        let mut w = *v_i;
        for _ in 0..n {
            let k1 = f(&w);
            let k2 = f(&(w + 0.5 * h * k1));
            let k3 = f(&(w + 0.5 * h * k2));
            let k4 = f(&(w + h * k3));
            w += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        w
    }
}
