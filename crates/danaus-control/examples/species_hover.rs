//! The hover of every shipped species with model (63), trimmed twice: for the least change
//! from the starting kinematics and for the least mean aerodynamic power (`Cost::Power`,
//! from the minimum-change trim on), with the body-mass-specific power of each.
//!
//! The fruit fly, the bumblebee and the hawkmoth fly the illustrative Berman-Wang laws of
//! `data/kinematics/berman_wang_example.toml` at their wingbeat frequencies from Berman &
//! Wang (2007), free: pitch phase, stroke amplitude, stroke plane and frequency
//! (`species_hover_spec`); the Monarch flies the authors' Fourier kinematics with the
//! (62) hover's free set (`monarch_hover_spec`).
//!
//! `cargo run --release -p danaus-control --example species_hover` prints the table as
//! CSV (`docs/species.md` quotes it).

use std::path::PathBuf;

use danaus_control::steady::{
    SPECIES_FREQUENCIES_HZ, SteadyFlight, at_frequency, berman_wang_hover_guess, hover,
    monarch_hover_spec, species_hover_spec,
};
use danaus_control::{Cost, Parameter, Params, TrimSpec};
use danaus_kinematics::FlightKinematics;
use danaus_morphology::Insect;

fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(path)
}

fn row(f: &SteadyFlight, mass: f64) {
    let p = |q: Parameter| f.parameters[q.name()];
    println!(
        "{},{},{:.1e},{},{:+.3},{:+.1},{:+.1},{:+.3},{:.5},{:.4e},{:.1}",
        f.name,
        match f.cost {
            Cost::Change => "change",
            Cost::Power => "power",
        },
        f.residual,
        f.iterations,
        p(Parameter::StrokeAmplitude),
        p(Parameter::StrokePlane).to_degrees(),
        p(Parameter::PitchPhase).to_degrees(),
        p(Parameter::Frequency),
        -f.means.aerodynamic_force[2] / f.weight,
        f.means.aerodynamic_power,
        f.means.aerodynamic_power / mass,
    );
}

fn both(
    name: &str,
    insect: &Insect,
    k: &FlightKinematics,
    spec: TrimSpec,
    guess: &Params,
) -> Result<(), Box<dyn std::error::Error>> {
    let mass = insect.mass_model().total_mass();
    for cost in [Cost::Change, Cost::Power] {
        let spec = TrimSpec {
            cost,
            ..spec.clone()
        };
        row(&hover(name, insect, k, &spec, guess)?, mass);
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!(
        "species,cost,residual,iterations,stroke_amplitude,stroke_plane_deg,pitch_phase_deg,\
         frequency,mean_force_z_over_weight,aerodynamic_power_w,power_per_mass_w_per_kg"
    );
    let bw = FlightKinematics::load(&data("kinematics/berman_wang_example.toml"))?;
    for (name, hz) in SPECIES_FREQUENCIES_HZ {
        let insect = Insect::load(&data(&format!("species/{name}.toml")))?;
        let k = at_frequency(&bw, hz)?;
        both(
            name,
            &insect,
            &k,
            species_hover_spec(),
            &berman_wang_hover_guess(),
        )?;
    }
    let monarch = Insect::load(&data("species/monarch.toml"))?;
    both(
        "monarch",
        &monarch,
        &FlightKinematics::monarch_paper(),
        monarch_hover_spec(),
        &Params::zeros(),
    )?;
    Ok(())
}
