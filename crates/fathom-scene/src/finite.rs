//! Every number in a scene must be finite: TOML's `nan` and `inf` are refused where they
//! stand, with the key they belong to, before the scene is read into its types.

use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// Where the first non-finite number of `text` is, and its key path (`a.b[2]`); none when
/// every number is finite (or the text does not parse: the main parse reports that).
pub(crate) fn first_non_finite(text: &str) -> Option<(Range<usize>, String)> {
    let doc = DeTable::parse(text).ok()?;
    table(doc.get_ref(), "")
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

fn table(t: &DeTable<'_>, path: &str) -> Option<(Range<usize>, String)> {
    t.iter()
        .find_map(|(k, v)| value(v, &join(path, k.get_ref())))
}

fn value(v: &toml::Spanned<DeValue<'_>>, path: &str) -> Option<(Range<usize>, String)> {
    match v.get_ref() {
        DeValue::Float(f) => {
            let raw = f.as_str().trim_start_matches(['+', '-']);
            (raw == "nan" || raw == "inf").then(|| (v.span(), path.to_owned()))
        }
        DeValue::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, e)| value(e, &format!("{path}[{i}]"))),
        DeValue::Table(t) => table(t, path),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_and_inf_are_found_with_their_key_and_finite_numbers_are_not() {
        let text = "a = 1.0\n[b]\nc = [0.5, -inf]\nd = { e = nan }\n";
        let (span, key) = first_non_finite(text).expect("found");
        assert_eq!(key, "b.c[1]");
        assert_eq!(&text[span], "-inf");
        assert!(first_non_finite("a = 1e300\nb = [1, 2.5]\n").is_none());
        assert_eq!(
            first_non_finite("[x]\ny = +nan\n").map(|(_, k)| k),
            Some("x.y".into())
        );
    }
}
