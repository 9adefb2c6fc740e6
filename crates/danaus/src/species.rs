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
    options.validate().map_err(|e| bad(e.to_string()))?;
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
/// their current values: every key its file wrote ([`Scenario::aero_keys`]; inside a
/// written sub-table other than `coefficients`, the sub-keys written) and every key whose
/// value differs from `AeroOptions::default()`'s (a sub-table that differs, whole). It is
/// also what [`Scenario::to_toml_string`] writes as `[dynamics.aero]`, so a written and
/// re-read scenario overrides the same keys with the same values.
///
/// # Errors
/// [`Error::Invalid`] if the options have no TOML form (a programming error: validated
/// options are plain numbers and names).
pub fn aero_overrides(scenario: &Scenario) -> Result<toml::Table> {
    let table = |o: &AeroOptions| {
        toml::Table::try_from(o).map_err(|e| Error::Invalid(format!("dynamics.aero: {e}")))
    };
    let (given, default) = (
        table(&scenario.dynamics.aero)?,
        table(&AeroOptions::default())?,
    );
    Ok(select_overrides(
        &given,
        scenario.aero_keys.as_ref(),
        &default,
    ))
}

/// The keys of `given` that `written` names or whose values differ from `default`'s;
/// written sub-tables (but `coefficients`) recursively, so that only their written or
/// changed sub-keys override. Written keys `given` lacks are kept as written.
fn select_overrides(
    given: &toml::Table,
    written: Option<&toml::Table>,
    default: &toml::Table,
) -> toml::Table {
    let mut out = toml::Table::new();
    for (key, value) in given {
        let w = written.and_then(|w| w.get(key));
        let d = default.get(key);
        if w.is_none() && d == Some(value) {
            continue;
        }
        let value = match (value, w, d) {
            (toml::Value::Table(v), Some(toml::Value::Table(w)), Some(toml::Value::Table(d)))
                if key != "coefficients" =>
            {
                toml::Value::Table(select_overrides(v, Some(w), d))
            }
            _ => value.clone(),
        };
        out.insert(key.clone(), value);
    }
    for (key, value) in written.into_iter().flatten() {
        if !given.contains_key(key) {
            out.insert(key.clone(), value.clone());
        }
    }
    out
}
