//! What a recording holds before its first sample: the entity paths, each run's colour,
//! the static entities (view coordinates, the reference path, the world's meshes, the
//! hulls, the series' names and colours) and the default blueprint. Logged on the worker
//! thread, from a copy of the [`RunInfo`].

use fathom_model::Plane;
use fathom_sim::world::Mesh;
use fathom_sim::{RecordError, RunInfo};
use rerun::RecordingStream;
use rerun::blueprint::{
    Blueprint, BlueprintActivation, ContainerLike, Grid, Horizontal, Spatial3DView, Tabs,
    TimePanel, TimeSeriesView,
};

use crate::backend;

/// The series of one plane, in the order of [`plane_paths`].
pub(crate) const PLANE_SERIES: usize = 7;

/// The plane series of the raw reference, in [`plane_paths`]: the same for every run, so
/// logged and styled by the first run only.
pub(crate) const REFERENCE: usize = 3;

/// The wave plots of a run (`plots/waves/<name>/<run>`): name, unit, and the value's index
/// in a wave row `[x y elevation X Y Z K M N]`.
pub(crate) const WAVE_SERIES: [(&str, &str, usize); 4] = [
    ("elevation", "m", 2),
    ("surge", "N", 3),
    ("heave", "N", 5),
    ("pitch", "N m", 7),
];

/// The station-keeping plots of a run (`plots/station/<name>/<run>`): name and unit.
pub(crate) const STATION_SERIES: [(&str, &str); 2] = [("force", "N"), ("moment", "N m")];

/// The entity path of quantity `q` of `run` in the tab `tab`: `plots/<tab>/<q>/<run>`.
pub(crate) fn series_path(tab: &str, q: &str, run: &str) -> String {
    format!("plots/{tab}/{q}/{run}")
}

/// The paler shade of a run's colour (a reference or an estimate beside the value).
fn pale([r, g, b]: [u8; 3]) -> rerun::Color {
    rerun::Color::from_rgb(r / 2 + 127, g / 2 + 127, b / 2 + 127)
}

/// Each run's colour in every view, by its index.
pub(crate) fn colour(run: usize) -> [u8; 3] {
    const PALETTE: [[u8; 3]; 6] = [
        [230, 120, 30],
        [40, 120, 220],
        [60, 170, 80],
        [200, 60, 160],
        [150, 150, 40],
        [90, 90, 90],
    ];
    PALETTE[run % PALETTE.len()]
}

/// Quantities per plane: entity names for x[0], x[1], x[2], and the plane input (the fin,
/// or the vehicle's own input: the Otter's `dn`).
fn names(plane: Plane, info: &RunInfo) -> ([&'static str; 3], &'static str) {
    (plane.state_names(), info.inputs[plane])
}

/// The state of `plane` the seed paper does not plot (steering: v; diving: theta).
pub(crate) fn aux_state(plane: Plane) -> usize {
    match plane {
        Plane::Steering => 0,
        Plane::Diving => 1,
    }
}

/// The entity paths of one plane and run, with the values per row: x0, x1, `[x2, x2_d]`,
/// the raw reference, the input, sigma, `[e, e_hat]`.
pub(crate) fn plane_paths(
    plane: Plane,
    run: &str,
    info: &RunInfo,
) -> [(String, usize); PLANE_SERIES] {
    let ([a, b, c], fin) = names(plane, info);
    [
        (format!("plots/{plane}/{a}/{run}"), 1),
        (format!("plots/{plane}/{b}/{run}"), 1),
        (format!("plots/{plane}/{c}/{run}"), 2),
        (format!("plots/{plane}/{c}/reference"), 1),
        (format!("plots/{plane}/{fin}/{run}"), 1),
        (format!("plots/{plane}/sigma/{run}"), 1),
        (format!("plots/{plane}/uncertainty/{run}"), 2),
    ]
}

/// Log everything static and the blueprint.
pub(crate) fn log_statics(rec: &RecordingStream, info: &RunInfo) -> Result<(), RecordError> {
    blueprint(rec, info)?;
    // A linear plane model has no pose: no 3D view for it.
    if !info.linear {
        rec.log_static("world", &rerun::ViewCoordinates::FRD())
            .map_err(backend)?;
    }
    reference_path(rec, info)?;
    world(rec, info)?;
    for (i, run) in info.runs.iter().enumerate() {
        if !info.linear {
            let [r, g, b] = colour(i);
            rec.log_static(
                format!("world/{run}/vehicle"),
                &mesh(&info.hull, [r, g, b, 255]),
            )
            .map_err(backend)?;
        }
        for plane in Plane::ALL.into_iter().filter(|&p| info.logs(p)) {
            plane_styles(rec, info, plane, i)?;
        }
        sensor_styles(rec, info, i)?;
        wave_styles(rec, info, i)?;
        allocation_styles(rec, info, i)?;
    }
    Ok(())
}

/// The names and colours of run `i`'s allocation series: commanded solid, unmet pale.
fn allocation_styles(rec: &RecordingStream, info: &RunInfo, i: usize) -> Result<(), RecordError> {
    if !info.allocation {
        return Ok(());
    }
    let run = &info.runs[i];
    let [r, g, b] = colour(i);
    let solid = rerun::Color::from_rgb(r, g, b);
    for (q, unit) in STATION_SERIES {
        rec.log_static(
            series_path("station", q, run),
            &rerun::SeriesLines::new()
                .with_names([
                    format!("{q} commanded ({unit}) {run}"),
                    format!("{q} unmet ({unit}) {run}"),
                ])
                .with_colors([solid, pale(colour(i))]),
        )
        .map_err(backend)?;
    }
    Ok(())
}

/// The names and colours of run `i`'s wave series, with their units.
fn wave_styles(rec: &RecordingStream, info: &RunInfo, i: usize) -> Result<(), RecordError> {
    if info.sea.is_none() {
        return Ok(());
    }
    let run = &info.runs[i];
    let [r, g, b] = colour(i);
    for (q, unit, _) in WAVE_SERIES {
        rec.log_static(
            series_path("waves", q, run),
            &rerun::SeriesLines::new()
                .with_names([format!("{q} ({unit}) {run}")])
                .with_colors([rerun::Color::from_rgb(r, g, b)]),
        )
        .map_err(backend)?;
    }
    Ok(())
}

/// The waypoint path the scene follows, when it follows one.
fn reference_path(rec: &RecordingStream, info: &RunInfo) -> Result<(), RecordError> {
    if info.reference_path.len() < 2 {
        return Ok(());
    }
    let path: Vec<[f32; 3]> = info
        .reference_path
        .iter()
        .map(|p| p.map(|c| c as f32))
        .collect();
    rec.log_static(
        "world/reference",
        &rerun::LineStrips3D::new([path.clone()])
            .with_colors([rerun::Color::from_rgb(200, 200, 200)]),
    )
    .map_err(backend)?;
    rec.log_static(
        "world/reference/waypoints",
        &rerun::Points3D::new(path)
            .with_radii([0.8])
            .with_colors([rerun::Color::from_rgb(230, 230, 230)]),
    )
    .map_err(backend)
}

/// The seabed and the obstacles as meshes.
fn world(rec: &RecordingStream, info: &RunInfo) -> Result<(), RecordError> {
    let Some(w) = &info.world else {
        return Ok(());
    };
    for (name, m) in &w.meshes {
        let (path, colour) = if name == "seabed" {
            ("world/seabed".to_owned(), [150, 120, 80, 255])
        } else {
            (format!("world/obstacles/{name}"), [120, 120, 130, 255])
        };
        rec.log_static(path, &mesh(m, colour)).map_err(backend)?;
    }
    Ok(())
}

/// A triangle mesh (NED, m) in one colour.
fn mesh((v, t): &Mesh, rgba: [u8; 4]) -> rerun::Mesh3D {
    let v: Vec<[f32; 3]> = v.iter().map(|p| p.map(|c| c as f32)).collect();
    rerun::Mesh3D::new(v)
        .with_triangle_indices(t.iter().copied())
        .with_albedo_factor(rerun::components::AlbedoFactor::from(rgba))
}

/// The names and colours of one plane's series of run `i` (the output and its prefiltered
/// reference in the run's colour and a paler one; the raw reference grey, once).
fn plane_styles(
    rec: &RecordingStream,
    info: &RunInfo,
    plane: Plane,
    i: usize,
) -> Result<(), RecordError> {
    let run = &info.runs[i];
    let (states, fin) = names(plane, info);
    let out = states[2];
    let [r, g, b] = colour(i);
    let labels: [Vec<String>; PLANE_SERIES] = [
        vec![format!("{} {run}", states[0])],
        vec![format!("{} {run}", states[1])],
        vec![format!("{out} {run}"), format!("{out}_d {run}")],
        vec![format!("{out} reference")],
        vec![format!("{fin} {run}")],
        vec![format!("sigma {run}")],
        vec![format!("e {run}"), format!("e_hat {run}")],
    ];
    let (solid, light) = (rerun::Color::from_rgb(r, g, b), pale([r, g, b]));
    let paths = plane_paths(plane, run, info);
    for (k, ((path, width), label)) in paths.into_iter().zip(labels).enumerate() {
        let colours = match (k, width) {
            (REFERENCE, _) => vec![rerun::Color::from_rgb(200, 200, 200)],
            (_, 2) => vec![solid, light],
            _ => vec![solid],
        };
        if k != REFERENCE || i == 0 {
            rec.log_static(
                path.as_str(),
                &rerun::SeriesLines::new()
                    .with_names(label)
                    .with_colors(colours),
            )
            .map_err(backend)?;
        }
    }
    Ok(())
}

/// The names and colours of run `i`'s range series, a line per beam.
fn sensor_styles(rec: &RecordingStream, info: &RunInfo, i: usize) -> Result<(), RecordError> {
    let Some(w) = &info.world else {
        return Ok(());
    };
    let run = &info.runs[i];
    let [r, g, b] = colour(i);
    for c in &w.sensors {
        let n = c.directions.len();
        let names: Vec<String> = (0..n)
            .map(|k| {
                if n == 1 {
                    run.clone()
                } else {
                    format!("{run} beam {k}")
                }
            })
            .collect();
        rec.log_static(
            format!("plots/sensors/{}/{run}", c.name),
            &rerun::SeriesLines::new()
                .with_names(names)
                .with_colors(vec![rerun::Color::from_rgb(r, g, b); n]),
        )
        .map_err(backend)?;
    }
    Ok(())
}

/// A tab `name` with one time-series view per quantity `q` of `plots/<name>/<q>` (the
/// runs' [`series_path`]s below it), titled
/// `<title> <q>`.
fn quantity_grid(name: &str, title: &str, quantities: &[&str]) -> ContainerLike {
    let views: Vec<ContainerLike> = quantities
        .iter()
        .map(|q| {
            TimeSeriesView::new(format!("{title} {q}"))
                .with_origin(format!("plots/{name}/{q}"))
                .into()
        })
        .collect();
    Grid::new(views).with_name(name).into()
}

/// The default layout: the 3D world beside one tab per plane, each a grid with one
/// time-series view per quantity holding every controller (so they compare at a glance),
/// on the `sim_time` timeline.
fn blueprint(rec: &RecordingStream, info: &RunInfo) -> Result<(), RecordError> {
    let mut tabs: Vec<ContainerLike> = Vec::new();
    for plane in Plane::ALL.into_iter().filter(|&p| info.logs(p)) {
        let (states, fin) = names(plane, info);
        let quantities = [states[0], states[1], states[2], fin, "sigma", "uncertainty"];
        let views: Vec<ContainerLike> = quantities
            .iter()
            .map(|q| {
                TimeSeriesView::new(*q)
                    .with_origin(format!("plots/{plane}/{q}"))
                    .into()
            })
            .collect();
        tabs.push(Grid::new(views).with_name(plane.name()).into());
    }
    if let Some(w) = info.world.as_ref().filter(|w| !w.sensors.is_empty()) {
        let views: Vec<ContainerLike> = w
            .sensors
            .iter()
            .map(|c| {
                TimeSeriesView::new(c.name.as_str())
                    .with_origin(format!("plots/sensors/{}", c.name))
                    .into()
            })
            .collect();
        tabs.push(Grid::new(views).with_name("sensors").into());
    }
    if info.allocation {
        let quantities = STATION_SERIES.map(|(q, _)| q);
        tabs.insert(0, quantity_grid("station", "station", &quantities));
    }
    if info.sea.is_some() {
        let quantities = WAVE_SERIES.map(|(q, _, _)| q);
        tabs.push(quantity_grid("waves", "wave", &quantities));
    }
    let plots: ContainerLike = Tabs::new(tabs).into();
    let root: ContainerLike = if info.linear {
        plots
    } else {
        Horizontal::new([
            Spatial3DView::new("world").with_origin("world").into(),
            plots,
        ])
        .into()
    };
    Blueprint::new(root)
        .with_time_panel(TimePanel::new().with_timeline("sim_time"))
        .send(rec, BlueprintActivation::default())
        .map_err(backend)
}
