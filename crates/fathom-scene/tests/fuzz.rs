//! The scene parser never panics: random mutations of every shipped scene (byte edits,
//! deleted and duplicated lines, swapped values) give a scene or a located error.

#![allow(missing_docs, reason = "tests")]

use fathom_scene::SceneSource;
use proptest::prelude::*;

fn shipped() -> Vec<String> {
    let root = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes"));
    let mut out = Vec::new();
    for dir in [
        root.to_path_buf(),
        root.join("paper"),
        root.join("missions"),
    ] {
        for e in std::fs::read_dir(dir).expect("scenes") {
            let p = e.expect("entry").path();
            if p.extension().is_some_and(|x| x == "toml") {
                out.push(std::fs::read_to_string(p).expect("text"));
            }
        }
    }
    out
}

#[derive(Debug, Clone)]
enum Edit {
    Byte(usize, u8),
    DeleteLine(usize),
    DuplicateLine(usize),
    Truncate(usize),
    Replace(usize, &'static str),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Byte(i, b)),
        any::<usize>().prop_map(Edit::DeleteLine),
        any::<usize>().prop_map(Edit::DuplicateLine),
        any::<usize>().prop_map(Edit::Truncate),
        (
            any::<usize>(),
            prop::sample::select(vec![
                "-1.0", "0", "nan", "inf", "\"x\"", "[", "1e400", "true", "[]", "{}", "= ="
            ])
        )
            .prop_map(|(i, s)| Edit::Replace(i, s)),
    ]
}

fn apply(text: &str, e: &Edit) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let n = lines.len().max(1);
    match e {
        Edit::Byte(i, b) => {
            let mut bytes = text.as_bytes().to_vec();
            if !bytes.is_empty() {
                let k = i % bytes.len();
                bytes[k] = *b;
            }
            return String::from_utf8_lossy(&bytes).into_owned();
        }
        Edit::DeleteLine(i) => {
            if !lines.is_empty() {
                lines.remove(i % n);
            }
        }
        Edit::DuplicateLine(i) => {
            if !lines.is_empty() {
                let l = lines[i % n].clone();
                lines.insert(i % n, l);
            }
        }
        Edit::Truncate(i) => return text.chars().take(i % (text.len() + 1)).collect(),
        Edit::Replace(i, s) => {
            if !lines.is_empty() {
                let k = i % n;
                if let Some((key, _)) = lines[k].split_once('=') {
                    lines[k] = format!("{key}= {s}");
                }
            }
        }
    }
    lines.join("\n")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenes_never_panic(which in any::<usize>(), edits in prop::collection::vec(edit(), 1..4)) {
        let scenes = shipped();
        let mut text = scenes[which % scenes.len()].clone();
        for e in &edits {
            text = apply(&text, e);
        }
        // A seabed CSV named by a scene is the shipped one next to the mission scenes.
        let read = |p: &std::path::Path| {
            let name = p.file_name().unwrap_or_default();
            std::fs::read_to_string(
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/missions").join(name),
            )
        };
        match SceneSource::new("fuzz.toml", text).parse_with_files(read) {
            Ok(_) => {}
            Err(err) => {
                let shown = err.to_string();
                prop_assert!(shown.starts_with("fuzz.toml"), "{shown}");
            }
        }
    }
}
