//! A species file's aerodynamics in a scenario: the `[aero]` table of a morphology file
//! (coefficient model, pitching axis and `C_rot`, ...; `data/species/*.toml`) is the
//! scenario's aerodynamic options unless its `[dynamics.aero]` overrides them key by key.
//! The air density and viscosity are the species file's own top-level keys
//! (`air_density`, `air_viscosity`) and reach the aerodynamics through the insect.
//!
//! The merge: every key of the scenario's `[dynamics.aero]` replaces the species' value;
//! a sub-table is merged key by key (`[dynamics.aero.chordwise]`), except the coefficient
//! model `[dynamics.aero.coefficients]`, which replaces the species' as a whole (its keys
//! belong to its `model`). The overrides ([`aero_overrides`]) are the keys the scenario's
//! file wrote (none for a scenario built in code) and every key of its `dynamics.aero` that
//! differs from `AeroOptions::default()`, with their current values; a scenario writes
//! exactly these as its `[dynamics.aero]` ([`Scenario::to_toml_string`]), so that build ->
//! write -> read -> resolve gives the same options.

use std::path::Path;

use danaus_aero::AeroOptions;
use danaus_morphology::Insect;

use crate::error::{Error, Result};
use crate::scenario::Scenario;

/// The aerodynamic options of `scenario` run on `insect` (loaded from `path`), or `None`
/// when the insect's file has no `[aero]` table (the scenario's own options then apply).
///
/// ```
/// use danaus::species::merge_aero;
/// let species: toml::Table = toml::from_str("pitch_axis = 0.25\nnodes = 12\n[coefficients]\nmodel = \"berman-wang\"\nc_t = 1.8\n")?;
/// let scenario: toml::Table = toml::from_str("nodes = 20\n")?;
/// let merged = merge_aero(&species, &scenario);
/// assert_eq!(merged["nodes"].as_integer(), Some(20));
/// assert_eq!(merged["pitch_axis"].as_float(), Some(0.25));
/// assert_eq!(merged["coefficients"]["c_t"].as_float(), Some(1.8));
/// # Ok::<(), toml::de::Error>(())
/// ```
///
/// # Errors
/// The species table's own errors as `<path>: aerodynamics: ...` naming the key (unknown,
/// mistyped, out of range); the merged table's as [`Error::Scenario`] naming the scenario,
/// the species file and the key.
pub fn species_aero(
    scenario: &Scenario,
    insect: &Insect,
    path: &Path,
) -> Result<Option<AeroOptions>> {
    let Some(species) = insect.aero_table() else {
        return Ok(None);
    };
    // The species table on its own first, so that its errors name its file.
    AeroOptions::for_insect(insect).map_err(|e| Error::in_file(path, Error::Aero(e)))?;
    let overrides = aero_overrides(scenario)?;
    let merged = merge_aero(species, &overrides);
    let bad = |message: String| Error::Scenario {
        origin: scenario.display_name().to_string(),
        message: format!(
            "[dynamics.aero] over the [aero] table of {}: {message}",
            path.display()
        ),
    };
    let options: AeroOptions = toml::Value::Table(merged)
        .try_into()
        .map_err(|e: toml::de::Error| bad(e.message().trim().replace('\n', " ")))?;
    match options.validate() {
        // Resolved against each wing when its model is built (the extended profile's
        // aspect ratio and Reynolds number).
        Ok(()) | Err(danaus_aero::AeroError::Unresolved { .. }) => {}
        Err(e) => return Err(bad(e.to_string())),
    }
    Ok(Some(options))
}

/// `species` with every key of `overrides` put over it: sub-tables merged key by key,
/// except `coefficients`, which is replaced whole.
pub fn merge_aero(species: &toml::Table, overrides: &toml::Table) -> toml::Table {
    let mut out = species.clone();
    for (key, value) in overrides {
        match (out.get_mut(key), value) {
            (Some(toml::Value::Table(base)), toml::Value::Table(over)) if key != "coefficients" => {
                *base = merge_aero(base, over);
            }
            _ => {
                out.insert(key.clone(), value.clone());
            }
        }
    }
    out
}

/// The `[dynamics.aero]` keys of `scenario` that override a species' `[aero]` table, with
/// their current values ([`crate::scenario::overrides::aero_overrides`] of the scenario's
/// options and written keys).
///
/// # Errors
/// [`Error::Invalid`] if the options have no TOML form (a programming error).
pub fn aero_overrides(scenario: &Scenario) -> Result<toml::Table> {
    crate::scenario::overrides::aero_overrides(&scenario.dynamics.aero, scenario.aero_keys.as_ref())
}

/// The aerodynamic options of `scenario` started from the profile `name` (`paper`,
/// `as-run`, `extended`) instead of its own: its overrides ([`aero_overrides`]) put over
/// that profile's options (`danaus loads --profile`).
///
/// ```
/// use danaus::Scenario;
/// use danaus::aero::AeroProfile;
/// let o = danaus::species::with_profile(&Scenario::monarch_default(), "extended")?;
/// assert_eq!(o.profile, AeroProfile::Extended);
/// assert!(o.induced.enabled && o.body.enabled);
/// assert!(danaus::species::with_profile(&Scenario::monarch_default(), "fast").is_err());
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// # Errors
/// [`Error::Invalid`] naming `--profile` for an unknown profile or options it refuses.
pub fn with_profile(scenario: &Scenario, name: &str) -> Result<AeroOptions> {
    let mut table = aero_overrides(scenario)?;
    table.insert("profile".into(), name.into());
    toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| {
            Error::Invalid(format!(
                "--profile {name}: {}",
                e.message().split_whitespace().collect::<Vec<_>>().join(" ")
            ))
        })
}
