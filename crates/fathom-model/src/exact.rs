//! Fixed-size arrays read from a file with their length checked: serde's own `[T; N]` reads
//! the first `N` entries of a longer list and drops the rest without a word, so a thruster
//! `position` of four numbers would be taken as its first three.

use serde::{Deserialize, Deserializer, de::Error};

/// `[T; N]` from a list of exactly `N` entries; another length is an error saying both.
/// Use as `#[serde(deserialize_with = "fathom_model::exact::array")]`.
pub fn array<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    let v: Vec<T> = Vec::deserialize(d)?;
    let len = v.len();
    v.try_into()
        .map_err(|_| D::Error::custom(format!("expected a list of {N} numbers, got {len}")))
}

#[cfg(test)]
mod tests {
    #[derive(Debug, serde::Deserialize)]
    struct P {
        #[serde(deserialize_with = "super::array")]
        position: [f64; 3],
    }

    #[test]
    fn a_list_of_another_length_is_refused_not_cut() {
        let ok: P = toml::from_str("position = [1.0, 2.0, 3.0]").expect("three");
        assert_eq!(
            ok.position.map(f64::to_bits),
            [1.0f64, 2.0, 3.0].map(f64::to_bits)
        );
        for bad in ["position = [1.0, 2.0, 3.0, 4.0]", "position = [1.0, 2.0]"] {
            let e = toml::from_str::<P>(bad).expect_err(bad).to_string();
            assert!(e.contains("expected a list of 3 numbers"), "{e}");
        }
    }
}
