//! The keys an aerodynamics table gives, read one by one for [`AeroOptions`]'s
//! deserialisation.

use serde::{Deserialize, Deserializer};

use super::AeroOptions;

/// Reads the given keys of an aerodynamics table one by one, so that an unknown key is
/// refused while the reader stands on it: the TOML error then names that key's line, not
/// the table's header.
pub(super) struct GivenKeys;

impl<'de> serde::de::Visitor<'de> for GivenKeys {
    type Value = toml::Table;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a table of aerodynamic options")
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<toml::Table, A::Error> {
        let mut table = toml::Table::new();
        while let Some(key) = map.next_key::<String>()? {
            let value = map.next_value_seed(KnownKey(&key))?;
            table.insert(key, value);
        }
        Ok(table)
    }
}

/// The value of one key, refused when the key alone is not an option
/// ([`AeroOptions::from_table`] of the one key says `unknown field`).
struct KnownKey<'a>(&'a str);

impl<'de> serde::de::DeserializeSeed<'de> for KnownKey<'_> {
    type Value = toml::Value;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<toml::Value, D::Error> {
        let value = toml::Value::deserialize(deserializer)?;
        let mut alone = toml::Table::new();
        alone.insert(self.0.to_string(), value.clone());
        match AeroOptions::from_table(alone) {
            Err(message) if message.contains("unknown field") => {
                Err(serde::de::Error::custom(message))
            }
            _ => Ok(value),
        }
    }
}
