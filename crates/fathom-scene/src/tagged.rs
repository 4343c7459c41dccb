//! Tables whose kind is picked by a key (`kind`, `shape`) and whose other keys depend on
//! the kind, alongside keys every kind has: the common keys are taken out of the table, the
//! rest is read as an internally tagged enum of per-kind structs that deny unknown keys, so
//! a key of another kind is an error listing the kind's keys.

use serde::de::{DeserializeOwned, Error};

use crate::Given;

/// A table being taken apart.
pub(crate) struct Parts(pub toml::Table);

impl Parts {
    /// Read the whole table.
    pub fn read<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::Deserialize;
        toml::Table::deserialize(d).map(Parts)
    }

    /// Take out the common key `key`, or its default when the table does not have it.
    pub fn take<T: DeserializeOwned, E: Error>(
        &mut self,
        key: &str,
        default: impl FnOnce() -> Option<T>,
    ) -> Result<T, E> {
        match self.0.remove(key) {
            Some(v) => v
                .try_into()
                .map_err(|e: toml::de::Error| E::custom(format!("`{key}`: {}", e.message()))),
            None => default().ok_or_else(|| E::custom(format!("missing field `{key}`"))),
        }
    }

    /// Take out the optional key `key` (`None` when the table does not have it).
    pub fn opt<T: DeserializeOwned, E: Error>(&mut self, key: &str) -> Result<Option<T>, E> {
        self.take(key, || Some(None))
    }

    /// Take out a quantity given in SI units as `si` or in degrees as `deg` (at most one).
    pub fn given<T: DeserializeOwned, E: Error>(
        &mut self,
        si: &str,
        deg: &str,
    ) -> Result<Option<Given<T>>, E> {
        match (self.opt(si)?, self.opt(deg)?) {
            (Some(_), Some(_)) => Err(E::custom(format!(
                "`{deg}`: give `{si}` or `{deg}`, not both"
            ))),
            (Some(v), None) => Ok(Some(Given::Si(v))),
            (None, Some(v)) => Ok(Some(Given::Deg(v))),
            (None, None) => Ok(None),
        }
    }

    /// Read the key `old` (an older name) as `new`; both given is an error at `old`.
    pub fn alias<E: Error>(&mut self, old: &str, new: &str) -> Result<(), E> {
        if let Some(v) = self.0.remove(old) {
            if self.0.contains_key(new) {
                return Err(E::custom(format!(
                    "`{old}`: {old} is the older name of {new}; give one"
                )));
            }
            self.0.insert(new.to_owned(), v);
        }
        Ok(())
    }

    /// The end of a table read key by key: a key left over is unknown, and the error lists
    /// `keys` as serde's derived tables do (so the nearest is suggested and the key's line
    /// found).
    pub fn finish<E: Error>(self, keys: &[&str]) -> Result<(), E> {
        self.known(keys)
    }

    /// Every key of the table is one of `keys`, or it is refused as [`Parts::finish`]
    /// refuses a key left over: checked before the keys are read, where a misspelt key
    /// would otherwise read as a missing one (`kapa` as no `kappa`).
    pub fn known<E: Error>(&self, keys: &[&str]) -> Result<(), E> {
        match self.0.keys().find(|k| !keys.contains(&k.as_str())) {
            None => Ok(()),
            Some(k) => {
                let list: Vec<String> = keys.iter().map(|k| format!("`{k}`")).collect();
                Err(E::custom(match list.len() {
                    1 => format!("unknown field `{k}`, expected {}", list[0]),
                    _ => format!("unknown field `{k}`, expected one of {}", list.join(", ")),
                }))
            }
        }
    }

    /// When the table lacks `tag`, a key that looks like a misspelling of it (`kinddx`,
    /// `knd`, `shapes`): at least as long as the tag less one, at most two edits away.
    fn misspelt(&self, tag: &str) -> Option<String> {
        if self.0.contains_key(tag) {
            return None;
        }
        self.0
            .keys()
            .filter(|k| k.len() + 1 >= tag.len() && strsim::levenshtein(k, tag) <= 2)
            .min_by_key(|k| strsim::levenshtein(k, tag))
            .cloned()
    }

    /// The rest as the kind enum `K`, tagged by `tag` (`default_kind` when absent); a
    /// missing key of the kind reads "a `<kind>` <what> needs `<key>`".
    pub fn kind<K: DeserializeOwned, E: Error>(
        mut self,
        tag: &str,
        default_kind: Option<&str>,
        what: &str,
    ) -> Result<K, E> {
        let misspelt = self.misspelt(tag);
        if let (false, Some(d)) = (self.0.contains_key(tag), default_kind) {
            self.0.insert(tag.into(), toml::Value::String(d.into()));
        }
        let kind = self
            .0
            .get(tag)
            .and_then(|v| v.as_str())
            .unwrap_or("")
            .to_owned();
        toml::Value::Table(self.0)
            .try_into()
            .map_err(|e: toml::de::Error| {
                if let Some(k) = &misspelt {
                    // Read as serde's own message, so the key's line is found and the tag
                    // suggested: a typo in the tag itself reads as no kind at all otherwise.
                    return E::custom(format!("unknown field `{k}`, expected `{tag}`"));
                }
                let m = e.message();
                match m.strip_prefix("missing field `") {
                    Some(rest) => E::custom(format!(
                        "a {kind} {what} needs `{}`",
                        rest.trim_end_matches('`')
                    )),
                    None => E::custom(m.replace(
                        ", there are no fields",
                        &format!(": the {kind} {what} has no keys of its own"),
                    )),
                }
            })
    }
}
