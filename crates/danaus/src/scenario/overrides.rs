//! Which of a scenario's `[dynamics.aero]` keys override a species file's `[aero]` table
//! ([`aero_overrides`]): what the scenario writes as its `[dynamics.aero]` and what
//! [`crate::species`] lays over the species' table. On the options alone, so the scenario
//! and the species modules both use it without importing each other.

use danaus_aero::AeroOptions;

use crate::error::{Error, Result};

/// The `[dynamics.aero]` keys of a scenario's aerodynamic `options` that override a
/// species' `[aero]` table, with their current values: every key its file wrote
/// (`written`, [`crate::Scenario::aero_keys`]; inside a
/// written sub-table other than `coefficients`, the sub-keys written) and every key whose
/// value differs from `AeroOptions::default()`'s (a sub-table that differs, whole). It is
/// also what [`crate::Scenario::to_toml_string`] writes as `[dynamics.aero]`, so a written and
/// re-read scenario overrides the same keys with the same values.
///
/// # Errors
/// [`Error::Invalid`] if the options have no TOML form (a programming error: validated
/// options are plain numbers and names).
pub fn aero_overrides(options: &AeroOptions, written: Option<&toml::Table>) -> Result<toml::Table> {
    let table = |o: &AeroOptions| {
        toml::Table::try_from(o).map_err(|e| Error::Invalid(format!("dynamics.aero: {e}")))
    };
    // Against the options of the scenario's own profile: the profile is the starting point
    // of the merged table (its `profile` key first), and only what the scenario changed
    // from the profile overrides the species' values.
    let profile = options.profile;
    let (given, default) = (table(options)?, table(&profile.options())?);
    let mut out = select_overrides(&given, written, &default);
    if profile != danaus_aero::AeroProfile::Paper {
        out.insert("profile".into(), profile.name().into());
    }
    Ok(out)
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
