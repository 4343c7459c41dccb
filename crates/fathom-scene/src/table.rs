//! Keys whose value is a table take a table only.
//!
//! serde's derived `Deserialize` of a struct also accepts a sequence, reading the fields by
//! position, so `disturbance = [0.1, 0.02]` would silently mean `{ amplitude = 0.1,
//! frequency = 0.02 }`. Fields of a table type go through these instead: anything but a
//! table is an error at that key's value ("invalid type: sequence, expected a table").

use std::fmt;
use std::marker::PhantomData;

use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};

struct TableOnly<T>(PhantomData<T>);

impl<'de, T: Deserialize<'de>> Visitor<'de> for TableOnly<T> {
    type Value = T;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a table")
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
        T::deserialize(serde::de::value::MapAccessDeserializer::new(map))
    }
}

/// A table-valued key.
pub(crate) fn one<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<T, D::Error> {
    d.deserialize_map(TableOnly(PhantomData))
}

/// An optional table-valued key (with `#[serde(default)]`: absent is `None`).
pub(crate) fn opt<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<T>, D::Error> {
    one(d).map(Some)
}

/// An array of tables (`[[controller]]`, `[[world.sensor]]`), each a table.
pub(crate) fn many<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    struct Tables<T>(PhantomData<T>);
    impl<'de, T: Deserialize<'de>> Visitor<'de> for Tables<T> {
        type Value = Vec<T>;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("an array of tables")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
            let mut out = Vec::new();
            while let Some(Table(t)) = seq.next_element::<Table<T>>()? {
                out.push(t);
            }
            Ok(out)
        }
    }
    d.deserialize_seq(Tables(PhantomData))
}

/// A value that must be a table (an element of [`many`], a key read through
/// `tagged::Parts`).
pub(crate) struct Table<T>(pub(crate) T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Table<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        one(d).map(Table)
    }
}

#[cfg(test)]
mod tests {
    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Pair {
        a: f64,
        b: f64,
    }
    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Holder {
        #[serde(default, deserialize_with = "super::opt")]
        pair: Option<Pair>,
    }

    #[test]
    fn an_array_where_a_table_is_expected_is_an_error() {
        let ok: Holder = toml::from_str("pair = { a = 1.0, b = 2.0 }").expect("a table");
        assert!(ok.pair.is_some());
        let e = toml::from_str::<Holder>("pair = [1.0, 2.0]").expect_err("an array");
        assert!(e.message().contains("expected a table"), "{}", e.message());
    }
}
