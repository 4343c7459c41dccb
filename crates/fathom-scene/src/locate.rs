//! Finding the span of a key path in the TOML text.

use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// Keys and the other names a scene may give them by: an older name (`#[serde(alias)]`),
/// or a degree form of another name.
const ALIASES: [(&str, &str); 2] = [("input_max", "fin_max"), ("input_max", "fin_max_deg")];

/// The span of the value at `path` (`a.b[2].c`), or of the deepest table found on the way.
/// A key given in its degree form (`fin_max_deg` for `fin_max`) or by an older name
/// ([`ALIASES`]) is found under either name.
pub(crate) fn find(text: &str, path: &str) -> Option<Range<usize>> {
    let doc = DeTable::parse(text).ok()?;
    let mut table = doc.get_ref();
    let mut best: Option<Range<usize>> = None;
    let segments: Vec<&str> = path.split('.').collect();
    for (i, seg) in segments.iter().enumerate() {
        let (name, index) = match seg.split_once('[') {
            Some((n, rest)) => (n, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (*seg, None),
        };
        let deg = format!("{name}_deg");
        let is_alias = |k: &str| ALIASES.iter().any(|(n, a)| *n == name && *a == k);
        let found = table
            .iter()
            .find(|(k, _)| k.get_ref().as_ref() == name)
            .or_else(|| table.iter().find(|(k, _)| *k.get_ref().as_ref() == *deg))
            .or_else(|| table.iter().find(|(k, _)| is_alias(k.get_ref().as_ref())));
        let Some((key, value)) = found else {
            return best;
        };
        best = Some(key.span());
        let mut value = value;
        if let Some(ix) = index {
            let arr = value.get_ref().as_array()?;
            value = arr.get(ix)?;
            best = Some(value.span());
        }
        let last = i + 1 == segments.len();
        match value.get_ref() {
            DeValue::Table(t) if !last => table = t,
            _ if last => {
                // Point at the value of a plain key, at the header of a table.
                let span = value.span();
                return Some(if span.is_empty() { key.span() } else { span });
            }
            _ => return best,
        }
    }
    best
}
