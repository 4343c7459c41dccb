//! fathom scene files: a TOML description of a run, parsed into validated, typed values.
//!
//! Unknown keys are rejected (with the nearest valid key suggested), and every error names
//! the file, the line and column, the key, and what was expected, and shows the offending
//! line. This crate does no physics; checks that need the model (a speed the vehicle cannot
//! trim at) are made by the simulator and reported through [`SceneSource::error_at`], so
//! they point at the key too. The schema is documented key by key in `docs/SCENES.md`.
//!
//! ```
//! use fathom_scene::SceneSource;
//! let text = "name = \"typo\"\n[vehicle]\nmodel = \"remus100\"\n[plant]\nkind = \"nonlinear\"\nspeed = 1.5\n[simulation]\nduraton = 10.0\n[[controller]]\nname = \"a\"\n";
//! let err = SceneSource::new("typo.toml", text).parse().expect_err("a typo");
//! assert_eq!(err.location.as_ref().map(|l| l.line), Some(8));
//! assert!(err.to_string().contains("did you mean `duration`?"), "{err}");
//! ```

mod error;
mod finite;
mod locate;
mod schema;
mod table;
mod tagged;

pub use error::{SceneError, SourceLocation};
pub use schema::*;

use std::path::{Path, PathBuf};

/// A scene file's text, kept for locating keys in error messages.
#[derive(Debug, Clone)]
pub struct SceneSource {
    /// The file name, as given.
    pub path: PathBuf,
    /// The whole text.
    pub text: String,
}

impl SceneSource {
    /// A source from a path and its text (the caller reads the file).
    pub fn new(path: impl AsRef<Path>, text: impl Into<String>) -> Self {
        Self {
            path: path.as_ref().to_path_buf(),
            text: text.into(),
        }
    }

    /// Parse and validate.
    ///
    /// A scene that names other files (a seabed grid in a CSV file) is an error here; parse
    /// it with [`SceneSource::parse_with_files`].
    pub fn parse(&self) -> Result<Scene, SceneError> {
        self.parse_with_files(|p| {
            Err(std::io::Error::other(format!(
                "{} is not loaded: this scene names another file (use parse_with_files)",
                p.display()
            )))
        })
    }

    /// Parse and validate, reading the files the scene names through `read` (paths relative
    /// to the scene file's directory). The caller decides where files come from.
    pub fn parse_with_files(
        &self,
        read: impl Fn(&Path) -> std::io::Result<String>,
    ) -> Result<Scene, SceneError> {
        self.refuse_non_finite("a scene")?;
        let mut raw: Scene = toml::from_str(&self.text).map_err(|e| self.toml_error(&e))?;
        if let Some(SeabedShape::Grid(g)) = raw
            .world
            .as_mut()
            .and_then(|w| w.seabed.as_mut())
            .map(|b| &mut b.shape)
            && let Some(csv) = &g.csv
        {
            let path = self.path.parent().unwrap_or(Path::new("")).join(csv);
            let key = "world.seabed.csv";
            let text = read(&path)
                .map_err(|e| self.error_at(key, format!("cannot read {}: {e}", path.display())))?;
            g.depths = parse_grid(&text).map_err(|(line, col, msg)| {
                self.error_at(key, format!("{}:{line}:{col}: {msg}", path.display()))
            })?;
        }
        if let Some(file) = raw.vehicle.file.clone() {
            if raw.vehicle.model != fathom_model::VehicleKind::File {
                return Err(self.error_at(
                    "vehicle.file",
                    format!(
                        "a vehicle file needs model = \"file\", not \"{}\"",
                        raw.vehicle.model
                    ),
                ));
            }
            let path = self.path.parent().unwrap_or(Path::new("")).join(&file);
            let text = read(&path).map_err(|e| {
                self.error_at(
                    "vehicle.file",
                    format!("cannot read {}: {e}", path.display()),
                )
            })?;
            raw.vehicle.definition = Some(SceneSource::new(&path, text).vehicle_file()?);
        }
        raw.check_keys()
            .map_err(|(path, message)| self.error_at(&path, message))?;
        Ok(raw)
    }

    /// Parse this source as a vehicle file (docs/VEHICLES.md) and check that it builds;
    /// every error names this file, the line and the key.
    pub fn vehicle_file(&self) -> Result<fathom_model::vehicles::file::VehicleFile, SceneError> {
        use fathom_model::vehicles::file::{FileVehicle, VehicleFile};
        self.refuse_non_finite("a vehicle file")?;
        let spec: VehicleFile = toml::from_str(&self.text).map_err(|e| self.toml_error(&e))?;
        match FileVehicle::new(spec.clone()) {
            Ok(_) => Ok(spec),
            Err(fathom_model::ModelError::InvalidFile { key, message }) => {
                Err(self.error_at(&key, message))
            }
            Err(e) => Err(self.error_at("rigid_body", e.to_string())),
        }
    }

    /// `Err` at the first `nan` or `inf` of the text (`what` names the kind of file).
    fn refuse_non_finite(&self, what: &str) -> Result<(), SceneError> {
        match finite::first_non_finite(&self.text) {
            Some((span, key)) => Err(SceneError::new(
                &self.path,
                &self.text,
                Some(span),
                Some(key),
                format!("must be a finite number (nan and inf are not allowed in {what})"),
            )),
            None => Ok(()),
        }
    }

    /// An error about the value at `path` (dotted, with `[i]` for array elements, such as
    /// `simulation.step` or `controller[1].diving.tau`).
    pub fn error_at(&self, path: &str, message: impl Into<String>) -> SceneError {
        let span = locate::find(&self.text, path);
        SceneError::new(
            &self.path,
            &self.text,
            span,
            Some(path.to_owned()),
            message.into(),
        )
    }

    fn toml_error(&self, e: &toml::de::Error) -> SceneError {
        let mut message = e.message().trim().to_owned();
        // A missing key whose misspelling the table has (`kinddx` for a tagged table's
        // `kind`): name the misspelt key, as an unknown one, so it is found and corrected.
        if let (Some(s), Some(name)) = (e.span(), missing_field(&message))
            && let Some(typo) = misspelling_in_table(&self.text, s.start, name)
        {
            message = format!("unknown field `{typo}`, expected `{name}`");
        }
        let message = match suggest(&message) {
            Some(s) => format!("{message}; did you mean `{s}`?"),
            None => message,
        };
        let mut span = e.span();
        // The key's whole path where the span is inside one, else the text it marks.
        let mut key = span.clone().and_then(|s| {
            locate::path_at(&self.text, s.start)
                .or_else(|| self.text.get(s).map(|k| k.trim().to_owned()))
        });
        // An error a table read key by key raised about one of its keys ("`tune`: ..."):
        // point at that key, named by its whole path, and say the rest.
        let mut message = message;
        if let (Some(s), Some((name, rest))) = (span.clone(), about_key(&message))
            && let Some(at) = key_in_table(&self.text, s.start, name)
        {
            key = locate::path_at(&self.text, at.start).or(Some(name.to_owned()));
            message = rest.to_owned();
            span = Some(at);
        }
        // A key the chosen kind does not have: point at the key, not at its table.
        if let (Some(s), Some(name)) = (span.clone(), unknown_field(&message))
            && let Some(at) = key_in_table(&self.text, s.start, name)
        {
            key = locate::path_at(&self.text, at.start).or(Some(name.to_owned()));
            span = Some(at);
        }
        SceneError::new(&self.path, &self.text, span, key, message)
    }
}

/// A grid of numbers, comma separated, one row per line (blank lines and `#` comments
/// skipped). Errors give the 1-based line and column.
fn parse_grid(text: &str) -> Result<Vec<Vec<f64>>, (usize, usize, String)> {
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let content = line.split('#').next().unwrap_or("");
        if content.trim().is_empty() {
            continue;
        }
        let mut row = Vec::new();
        let mut col = 1;
        for field in content.split(',') {
            let v = field.trim();
            let depth = v.parse::<f64>().ok().filter(|d| d.is_finite());
            row.push(depth.ok_or_else(|| {
                (
                    i + 1,
                    col + field.len() - field.trim_start().len(),
                    format!("expected a finite depth (m), got `{v}`"),
                )
            })?);
            col += field.len() + 1;
        }
        rows.push(row);
    }
    Ok(rows)
}

/// The `x` of serde's "unknown field `x`, ...".
fn unknown_field(message: &str) -> Option<&str> {
    message.strip_prefix("unknown field `")?.split('`').next()
}

/// The `x` and the rest of "`x`: rest", an error about the key `x` of a table.
fn about_key(message: &str) -> Option<(&str, &str)> {
    let (name, rest) = message.strip_prefix('`')?.split_once("`: ")?;
    (!name.is_empty() && !name.contains([' ', '`'])).then_some((name, rest))
}

/// The `x` of serde's "missing field `x`".
fn missing_field(message: &str) -> Option<&str> {
    message.strip_prefix("missing field `")?.split('`').next()
}

/// The keys (`name = ...`) of the table that starts at byte `from` (the table's header or
/// inline table, up to the next `[` header), with their spans.
fn keys_in_table(text: &str, from: usize) -> Vec<(&str, std::ops::Range<usize>)> {
    let mut keys = Vec::new();
    let Some(mut offset) = text.get(..from).map(|t| t.rfind('\n').map_or(0, |i| i + 1)) else {
        return keys;
    };
    for (n, line) in text[offset..].split_inclusive('\n').enumerate() {
        if n > 0 && line.trim_start().starts_with('[') {
            break;
        }
        let code = line.split('#').next().unwrap_or("");
        for (i, _) in code.match_indices('=') {
            let before = code[..i].trim_end();
            let start = before
                .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'))
                .map_or(0, |j| j + 1);
            let head = before[..start].trim_end();
            let name = &before[start..];
            if !name.is_empty() && (head.is_empty() || head.ends_with(['{', ','])) {
                keys.push((name, offset + start..offset + start + name.len()));
            }
        }
        offset += line.len();
    }
    keys
}

/// The span of `name = ...` in the table that starts at byte `from`.
fn key_in_table(text: &str, from: usize, name: &str) -> Option<std::ops::Range<usize>> {
    keys_in_table(text, from)
        .into_iter()
        .find_map(|(k, span)| (k == name).then_some(span))
}

/// A key of the table at `from` that looks like a misspelling of the missing key `name`:
/// at least as long as it less one, at most two edits away (`kinddx`, `knd` for `kind`;
/// not `kd`, a PID gain).
fn misspelling_in_table<'t>(text: &'t str, from: usize, name: &str) -> Option<&'t str> {
    keys_in_table(text, from)
        .into_iter()
        .map(|(k, _)| k)
        .filter(|k| *k != name && k.len() + 1 >= name.len())
        .map(|k| (strsim::levenshtein(k, name), k))
        .filter(|(d, _)| *d <= 2)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

/// From serde's "unknown field `x`, expected one of `a`, `b`" pick the nearest valid key.
fn suggest(message: &str) -> Option<String> {
    let rest = message.strip_prefix("unknown field `")?;
    let (got, rest) = rest.split_once('`')?;
    let candidates: Vec<&str> = rest
        .split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, s)| s)
        .collect();
    candidates
        .iter()
        .map(|c| (strsim::levenshtein(got, c), *c))
        .filter(|(d, c)| *d <= 2.max(c.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c.to_owned())
}

#[cfg(test)]
mod docs_defaults {
    //! The defaults of the schema are the ones `docs/SCENES.md` states: each table row's
    //! default column, read as numbers, equals what a minimal scene parses to.

    use super::*;

    const DOC: &str = include_str!("../../../docs/SCENES.md");

    /// The numbers in the default column of the row whose key column is `keys`.
    fn documented(keys: &str) -> Vec<f64> {
        let row = DOC
            .lines()
            .find(|l| l.starts_with(&format!("| {keys} |")))
            .unwrap_or_else(|| panic!("docs/SCENES.md has no row for {keys}"));
        let default = row.split('|').nth(3).unwrap_or("");
        default
            .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
            .filter_map(|w| w.trim_matches('e').parse().ok())
            .collect()
    }

    fn minimal() -> Scene {
        let text = r#"
name = "defaults"
[vehicle]
model = "nps-auv2"
[plant]
kind = "nonlinear"
speed = 1.2
[simulation]
duration = 1.0
[reference.steering]
kind = "constant"
value = 0.0
[reference.diving]
kind = "constant"
value = 10.0
[environment]
current = { speed = 0.1 }
waves = { hs = 1.0, peak_period = 8.0 }
[[controller]]
name = "a"
steering = { kind = "ude-smc", surface = [0.01, 0.08, 0.05] }
diving = { kind = "pid", tune = { crossover = 0.3 } }
[world]
seabed = { depth = 50.0 }
[[world.sensor]]
name = "sonar"
kind = "sonar"
max_range = 50.0
"#;
        SceneSource::new("defaults.toml", text)
            .parse()
            .unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn every_default_in_the_schema_is_the_one_the_docs_state() {
        let s = minimal();
        let (ControllerSpec::UdeSmc(ude), Some(ControllerSpec::Pid(pid))) = (
            s.controllers[0].steering.clone().expect("steering"),
            s.controllers[0].diving.clone(),
        ) else {
            panic!("the kinds of the minimal scene");
        };
        let current = s.environment.current.expect("current");
        let waves = s.environment.waves.expect("waves");
        assert_eq!(waves.spectrum, WaveSpectrumSpec::Jonswap { gamma: None });
        assert_eq!(waves.loads, WaveLoadsSpec::FroudeKrylov);
        assert_eq!((waves.direction_deg, waves.directions), (0.0, None));
        let world = s.world.expect("world");
        let sensor = &world.sensors[0];
        let SensorKind::Sonar { beams, fov_deg } = sensor.kind else {
            panic!("a sonar");
        };
        let PidGainsSpec::Tuned(tune) = pid.gains else {
            panic!("tuned gains");
        };
        let cases: Vec<(&str, Vec<f64>)> = vec![
            ("`step`", vec![s.simulation.step]),
            ("`rtol`, `atol`", vec![s.simulation.rtol, s.simulation.atol]),
            ("`k`", vec![ude.k]),
            ("`tau`", vec![ude.tau]),
            ("`derivative_filter`", vec![pid.derivative_filter]),
            (
                "`input_max` / `fin_max_deg`",
                vec![
                    s.controllers[0]
                        .steering
                        .as_ref()
                        .expect("steering")
                        .input_max(),
                ],
            ),
            ("`direction_deg`", vec![current.direction_deg]),
            ("`vertical`", vec![current.vertical]),
            ("`components`", vec![f64::from(waves.components)]),
            ("`max_frequency`", vec![waves.max_frequency]),
            ("`rate`", vec![sensor.rate]),
            ("`noise_std`", vec![sensor.noise_std]),
            ("`beams`, `fov_deg`", vec![beams as f64, fov_deg]),
            ("`log_rate`", vec![s.output.log_rate]),
            ("`settle`", vec![s.output.settle]),
        ];
        for (keys, want) in cases {
            let got = documented(keys);
            assert_eq!(
                got, want,
                "docs/SCENES.md row {keys}: documented {got:?}, schema {want:?}"
            );
        }
        let tune_row = DOC
            .lines()
            .find(|l| l.starts_with("| `tune` |"))
            .expect("a tune row");
        for (k, v) in [
            ("phase_margin_deg", tune.phase_margin_deg),
            ("integral_ratio", tune.integral_ratio),
        ] {
            assert!(
                tune_row.contains(&format!("{k} = {v}")),
                "tune row: {k} = {v}"
            );
        }
    }
}

#[cfg(test)]
mod aliases {
    //! `fin_max`, the older name of `input_max`, still reads the same limit, and an error
    //! about the limit points at the key as the file spells it.

    use super::*;

    fn scene(limit: &str) -> String {
        format!(
            "name = \"alias\"\n[vehicle]\nmodel = \"remus100\"\n[plant]\nkind = \"nonlinear\"\nspeed = 1.5\n[simulation]\nduration = 1.0\n[reference.diving]\nkind = \"constant\"\nvalue = 5.0\n[[controller]]\nname = \"a\"\ndiving = {{ kind = \"pid\", kp = 1.0, ki = 0.0, kd = 0.0, {limit} }}\n"
        )
    }

    #[test]
    fn fin_max_is_an_alias_of_input_max() {
        let parse = |limit: &str| {
            SceneSource::new("alias.toml", scene(limit))
                .parse()
                .unwrap_or_else(|e| panic!("{e}"))
        };
        let new = parse("input_max = 0.3");
        let old = parse("fin_max = 0.3");
        assert_eq!(new, old);
        let limit = new.controllers[0]
            .diving
            .as_ref()
            .map(ControllerSpec::input_max);
        assert_eq!(limit, Some(0.3));
    }

    #[test]
    fn a_bad_limit_points_at_the_key_as_written() {
        for key in ["input_max", "fin_max", "fin_max_deg"] {
            let err = SceneSource::new("alias.toml", scene(&format!("{key} = -1.0")))
                .parse()
                .expect_err("a negative limit");
            let at = err.location.as_ref().expect("a location");
            assert_eq!(at.line, 14, "{key}: {err}");
            let key_at = at
                .text
                .find(&format!("{key} ="))
                .expect("the key on the line");
            assert!(
                at.column > key_at,
                "{key}: marks the key's value, not its table: {err}"
            );
        }
    }
}

#[cfg(test)]
mod error_order {
    //! Of several faults, the one first in the file is reported first: tables are read in
    //! the file's order, not their names' (toml's `preserve_order`).

    use super::*;

    #[test]
    fn the_first_fault_in_the_file_is_the_one_reported() {
        let text = "name = \"two\"\n[vehicle]\nmodel = \"remus100\"\n[plant]\nkind = \"nonlinear\"\nspeed = 1.5\n[simulation]\nduraton = 10.0\n[reference.steering]\nkind = \"waypoints\"\nwaypoints = [[0.0, 0.0], [100.0, 0.0]]\nlaw = \"alos3\"\n[[controller]]\nname = \"a\"\n";
        let err = SceneSource::new("two.toml", text)
            .parse()
            .expect_err("two faults");
        assert_eq!(err.location.as_ref().map(|l| l.line), Some(8), "{err}");
    }
}
