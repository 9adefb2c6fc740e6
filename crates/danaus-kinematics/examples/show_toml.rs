//! Prints the embedded Monarch kinematics as TOML.
fn main() {
    print!(
        "{}",
        danaus_kinematics::FlightKinematics::monarch_paper().to_toml_string()
    );
}
