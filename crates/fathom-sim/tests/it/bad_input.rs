//! The whole run path never panics, hangs or accepts a bad value without a location: every
//! shipped scene with one value mutated (0, -1, 1e-300, 1e300, nan, inf, an empty array, an
//! array one longer or one shorter, a string, a table) or one structure broken (a line
//! dropped or duplicated, the file truncated) is parsed, built and run (capped at 20 s of
//! simulated time); it must give a run, or an error that names its line, within 5 s.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use fathom_scene::SceneSource;
use fathom_sim::Plan;
use proptest::prelude::*;

use crate::repo;

fn shipped() -> Vec<(std::path::PathBuf, String)> {
    let mut out = Vec::new();
    for dir in ["scenes", "scenes/paper", "scenes/missions"] {
        let mut files: Vec<_> = std::fs::read_dir(repo().join(dir))
            .expect("scenes")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        for p in files {
            let text = std::fs::read_to_string(&p).expect("text");
            out.push((p, text));
        }
    }
    out
}

/// Byte ranges of the numbers of `text` outside strings and comments.
fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let b = text.as_bytes();
    let (mut out, mut i, mut in_str, mut in_comment) = (Vec::new(), 0, false, false);
    while i < b.len() {
        let c = b[i];
        if c == b'\n' {
            in_comment = false;
        } else if !in_comment && c == b'"' {
            in_str = !in_str;
        } else if !in_str && c == b'#' {
            in_comment = true;
        } else if !in_str && !in_comment && (c.is_ascii_digit() || c == b'-') {
            let prev = if i > 0 { b[i - 1] } else { b' ' };
            if matches!(prev, b' ' | b'[' | b',' | b'=' | b'{') {
                let start = i;
                i += 1;
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b"._+-".contains(&b[i])) {
                    i += 1;
                }
                if text[start..i].parse::<f64>().is_ok() {
                    out.push(start..i);
                }
                continue;
            }
        }
        i += 1;
    }
    out
}

/// Byte ranges of the one-line arrays of `text` (`[` .. `]` on one line, after `=`).
fn arrays(text: &str) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let code = line.split('#').next().unwrap_or("");
        if let (Some(eq), false) = (code.find('='), code.trim_start().starts_with('['))
            && let (Some(a), Some(z)) = (code[eq..].find('['), code.rfind(']'))
            && eq + a < z
            && !code[eq + a + 1..z].contains('[')
        {
            out.push(offset + eq + a..offset + z + 1);
        }
        offset += line.len();
    }
    out
}

#[derive(Debug, Clone)]
enum Mutation {
    Value(usize, &'static str),
    Array(usize, u8),
    DropLine(usize),
    DuplicateLine(usize),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let values = vec![
        "0", "-1", "1e-300", "1e300", "nan", "inf", "-inf", "[]", "\"x\"", "{}",
    ];
    prop_oneof![
        4 => (any::<usize>(), prop::sample::select(values)).prop_map(|(i, v)| Mutation::Value(i, v)),
        2 => (any::<usize>(), 0u8..3).prop_map(|(i, k)| Mutation::Array(i, k)),
        1 => any::<usize>().prop_map(Mutation::DropLine),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let splice = |r: std::ops::Range<usize>, with: &str| {
        format!("{}{with}{}", &text[..r.start], &text[r.end..])
    };
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    match m {
        Mutation::Value(i, v) => {
            let n = numbers(text);
            if n.is_empty() {
                return text.to_owned();
            }
            splice(n[i % n.len()].clone(), v)
        }
        Mutation::Array(i, kind) => {
            let a = arrays(text);
            if a.is_empty() {
                return text.to_owned();
            }
            let r = a[i % a.len()].clone();
            let inner = &text[r.start + 1..r.end - 1];
            let with = match kind {
                0 => "[]".to_owned(),
                1 => format!("[{inner}, 1.0]"),
                _ => {
                    let cut = inner.rfind(',').unwrap_or(0);
                    format!("[{}]", &inner[..cut])
                }
            };
            splice(r, &with)
        }
        Mutation::DropLine(i) => {
            let k = i % lines.len().max(1);
            lines
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != k)
                .map(|(_, l)| *l)
                .collect()
        }
        Mutation::DuplicateLine(i) => {
            let k = i % lines.len().max(1);
            let mut out: Vec<&str> = lines.clone();
            if let Some(l) = lines.get(k) {
                out.insert(k, l);
            }
            out.concat()
        }
        Mutation::Truncate(i) => {
            let mut k = i % text.len().max(1);
            while !text.is_char_boundary(k) {
                k -= 1;
            }
            text[..k].to_owned()
        }
    }
}

/// Parse, build and run `text` as the file `path`; `Err` describes what is wrong with the
/// outcome (a panic, an error without a line, too slow).
fn check(path: &std::path::Path, text: &str) -> Result<(), String> {
    let started = Instant::now();
    let source = SceneSource::new(path, text);
    let outcome = catch_unwind(AssertUnwindSafe(|| -> Result<(), String> {
        let mut scene = match source.parse_with_files(|p| std::fs::read_to_string(p)) {
            Ok(s) => s,
            Err(e) if e.location.is_some() => return Ok(()),
            Err(e) => return Err(format!("a scene error without a line: {e}")),
        };
        scene.simulation.duration = scene.simulation.duration.min(20.0);
        if scene.simulation.step > scene.simulation.duration {
            return Ok(());
        }
        let sc = match Plan::resolve(&scene) {
            Ok(sc) => sc,
            Err(e) => {
                return match e.locate_in(&source) {
                    Ok(e) if e.location.is_some() => Ok(()),
                    Ok(e) => Err(format!("a plan error without a line: {e}")),
                    Err(e) => Err(format!("a plan error that names no scene key: {e}")),
                };
            }
        };
        fathom_sim::run(&sc, &mut [], &AtomicBool::new(false), &mut |_, _| {})
            .map(|_| ())
            .map_err(|e| format!("the run failed outside a run: {e}"))
    }));
    let elapsed = started.elapsed();
    match outcome {
        Err(_) => Err("panicked".into()),
        Ok(r) if elapsed > Duration::from_secs(5) => Err(format!("took {elapsed:?} ({r:?})")),
        Ok(r) => r,
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("FATHOM_BAD_INPUT_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(2000),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn a_mutated_shipped_scene_runs_or_names_its_line(pick in any::<usize>(), m in mutation()) {
        let scenes = shipped();
        let (path, text) = &scenes[pick % scenes.len()];
        let mutated = apply(text, &m);
        // In a thread, so a case that hangs is reported (its thread is left behind).
        let (tx, rx) = std::sync::mpsc::channel();
        let (p, t) = (path.clone(), mutated.clone());
        std::thread::spawn(move || {
            let _ = tx.send(check(&p, &t));
        });
        let result = rx
            .recv_timeout(Duration::from_secs(10))
            .unwrap_or_else(|_| Err("hung (no answer in 10 s)".into()));
        if let Err(why) = result {
            prop_assert!(false, "{}: {m:?}: {why}\n--- scene ---\n{mutated}", path.display());
        }
    }
}

/// The bad-scene corpus (`tests/scenes/bad/expected.txt`) through the library, as every
/// caller meets it: each file is refused by `SceneSource::parse_with_files` or by
/// `Plan::resolve` (located in the file by `SimError::locate_in`), at the expected line and
/// saying the expected words. The CLI's tests check the same files' exit codes.
#[test]
fn the_bad_scene_corpus_is_refused_by_the_library_at_its_lines() {
    let corpus = fathom_fixtures::bad_scenes();
    for bad in &corpus {
        let (file, path) = (&bad.file, &bad.path);
        let source = SceneSource::new(path, std::fs::read_to_string(path).expect("scene"));
        let err = match source.parse_with_files(|p| std::fs::read_to_string(p)) {
            Err(e) => e,
            Ok(scene) => match Plan::resolve(&scene) {
                Err(e) => e
                    .locate_in(&source)
                    .unwrap_or_else(|e| panic!("{file}: not a scene error: {e}")),
                Ok(_) => panic!("{file}: resolved, but it should be refused"),
            },
        };
        let at = err.location.as_ref().map(|l| l.line);
        assert_eq!(at, Some(bad.line), "{file}: the line of\n{err}");
        let text = err.to_string();
        for w in &bad.words {
            assert!(
                text.contains(w.as_str()),
                "{file}: should say `{w}`:\n{text}"
            );
        }
    }
    let n = corpus.len();
    assert!(n >= 27, "the corpus has {n} files");
}
