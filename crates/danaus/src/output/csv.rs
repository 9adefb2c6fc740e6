//! The trajectory table `trajectory.csv`: one header row, one row per output time, SI
//! units, vectors in F_I (NED) unless the column says otherwise.

use std::path::Path;

use crate::error::{Error, Result};
use crate::output::atomic::write_atomic;
use crate::simulate::{Sample, Trajectory};

/// The column names, in order: `t,x,y,z,vx,vy,vz` first (s, m, m/s; F_I, NED), then the
/// acceleration, the thorax attitude (3-2-1 Euler angles, rad) and angular velocity
/// (F_B, rad/s), the wing angles (rad), the abdomen pitch (rad), a downstroke flag, the
/// forces (N), the aerodynamic moments about the wing roots (N m), the aerodynamic
/// power of each wing (W), the joint torques of eq. (61) (N m, F_B), the joint powers (W)
/// and the kinetic energy (J).
pub const COLUMNS: &[&str] = &[
    "t",
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz", // state
    "ax",
    "ay",
    "az", // acceleration, F_I
    "roll",
    "pitch",
    "yaw", // thorax attitude
    "omega_x",
    "omega_y",
    "omega_z", // thorax angular velocity, F_B
    "phi_r",
    "theta_r",
    "psi_r",
    "phi_l",
    "theta_l",
    "psi_l",   // wing angles
    "theta_a", // abdomen pitch relative to the thorax
    "downstroke",
    "f_aero_x",
    "f_aero_y",
    "f_aero_z", // total aerodynamic force, F_I
    "f_coupling_x",
    "f_coupling_y",
    "f_coupling_z", // inertial coupling force, F_I
    "f_right_x",
    "f_right_y",
    "f_right_z", // right-wing aero force, F_R
    "f_left_x",
    "f_left_y",
    "f_left_z", // left-wing aero force, F_L
    "m_right_x",
    "m_right_y",
    "m_right_z", // right-wing aero moment about the root, F_R
    "m_left_x",
    "m_left_y",
    "m_left_z", // left-wing aero moment about the root, F_L
    "power_right",
    "power_left", // aerodynamic power of each wing
    "tau_r_x",
    "tau_r_y",
    "tau_r_z", // joint torque of the right wing, eq. (61), F_B
    "tau_l_x",
    "tau_l_y",
    "tau_l_z", // joint torque of the left wing, F_B
    "tau_a_x",
    "tau_a_y",
    "tau_a_z", // joint torque of the abdomen, F_B
    "joint_power_r",
    "joint_power_l",
    "joint_power_a",  // tau_i . (Q_i Omega_i)
    "kinetic_energy", // whole vehicle
];

/// The values of one row, in the order of [`COLUMNS`].
pub fn row(s: &Sample) -> Vec<f64> {
    let e = s.euler_angles();
    let mut v = Vec::with_capacity(COLUMNS.len());
    v.push(s.t);
    v.extend(s.position.iter());
    v.extend(s.velocity.iter());
    v.extend(s.acceleration.iter());
    v.extend(e);
    v.extend(s.angular_velocity.iter());
    v.extend([s.right_wing.phi, s.right_wing.theta, s.right_wing.psi]);
    v.extend([s.left_wing.phi, s.left_wing.theta, s.left_wing.psi]);
    v.push(s.abdomen_pitch);
    v.push(if s.is_downstroke() { 1.0 } else { 0.0 });
    v.extend(s.aero_force.iter());
    v.extend(s.coupling_force.iter());
    v.extend(s.right_load.force.iter());
    v.extend(s.left_load.force.iter());
    v.extend(s.right_load.moment.iter());
    v.extend(s.left_load.moment.iter());
    v.push(s.right_aero_power);
    v.push(s.left_aero_power);
    for tau in &s.joint_torques {
        v.extend(tau.iter());
    }
    v.extend(s.joint_power);
    v.push(s.kinetic_energy);
    v
}

/// Writes `trajectory` to `path` atomically. Refuses non-finite values (naming the
/// column and time) rather than writing NaN.
pub fn write_trajectory_csv(path: &Path, trajectory: &Trajectory) -> Result<()> {
    let rows: Vec<Vec<f64>> = trajectory.samples.iter().map(row).collect();
    debug_assert!(rows.iter().all(|r| r.len() == COLUMNS.len()));
    for (s, r) in trajectory.samples.iter().zip(&rows) {
        if let Some(i) = r.iter().position(|x| !x.is_finite()) {
            return Err(Error::Simulation {
                t: s.t,
                message: format!("column {} is not finite ({})", COLUMNS[i], r[i]),
            });
        }
    }
    write_atomic(path, |w| {
        let io = |source| Error::Write {
            path: path.to_path_buf(),
            source,
        };
        writeln!(w, "{}", COLUMNS.join(",")).map_err(io)?;
        for r in &rows {
            let line: Vec<String> = r.iter().map(|x| format!("{x:.9e}")).collect();
            writeln!(w, "{}", line.join(",")).map_err(io)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_has_one_value_per_column_and_names_are_unique() {
        let mut s = crate::Scenario::monarch_default();
        s.duration = crate::Duration::Wingbeats(0.1);
        let t = crate::simulate(&s).unwrap();
        for smp in &t.samples {
            assert_eq!(row(smp).len(), COLUMNS.len());
        }
        let mut names: Vec<&str> = COLUMNS.to_vec();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), COLUMNS.len());
    }
}
