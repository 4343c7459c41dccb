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

/// The dotted path (`controller[0].diving.tune`) of the key whose name or value holds the
/// byte `offset`, the deepest one.
pub(crate) fn path_at(text: &str, offset: usize) -> Option<String> {
    let doc = DeTable::parse(text).ok()?;
    let mut path = Vec::new();
    table_path(doc.get_ref(), offset, &mut path).then(|| path.join("."))
}

/// Push onto `path` the segments down to the key at `offset` in `table`; `false` if none.
fn table_path(table: &DeTable<'_>, offset: usize, path: &mut Vec<String>) -> bool {
    for (key, value) in table.iter() {
        let name = key.get_ref().as_ref();
        if key.span().contains(&offset) {
            path.push(name.to_owned());
            return true;
        }
        path.push(name.to_owned());
        if value_path(value, offset, path) {
            return true;
        }
        path.pop();
    }
    false
}

/// The segments below a value down to the key at `offset`; a leaf value holding it ends
/// the path at its key.
fn value_path(value: &toml::Spanned<DeValue<'_>>, offset: usize, path: &mut Vec<String>) -> bool {
    match value.get_ref() {
        DeValue::Table(t) => table_path(t, offset, path) || value.span().contains(&offset),
        // An element's index goes on its key's segment (`obstacle[1]`), and comes off again
        // when the offset is not in that element.
        DeValue::Array(items) => items.iter().enumerate().any(|(i, item)| {
            let Some(base) = path.last().map(String::len) else {
                return false;
            };
            if let Some(last) = path.last_mut() {
                last.push_str(&format!("[{i}]"));
            }
            let found = value_path(item, offset, path);
            if !found && let Some(last) = path.last_mut() {
                last.truncate(base);
            }
            found
        }),
        _ => value.span().contains(&offset),
    }
}
