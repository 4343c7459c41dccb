//! `[environment.waves]` resolved: the sea drawn once from its seed, and the spheroid its
//! loads act on (the AUVs' hull of revolution).

use std::sync::Arc;

use fathom_model::hull::Hull;
use fathom_model::waves::{Sea, SeaSpectrum, SpectrumError, Spheroid, WaveLoadModel, directional};
use fathom_scene::{Scene, WaveLoadsSpec, WaveSpectrumSpec, WavesSpec};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;

use super::{scene_err, unsupported};
use crate::SimError;

/// The sea's own stream of a seed's ChaCha8 draws, so that the sea never shares draws with
/// the uncertainty or a current drawn from the same seed.
const SEA_STREAM: u64 = 0x5EA;

/// A scene's sea, drawn: the surface every run of the plan shares, and the spheroid of the
/// vehicle's hull that its loads act on.
#[derive(Debug, Clone)]
pub struct WavesPlan {
    /// The sea as the scene gives it.
    pub spec: WavesSpec,
    /// The surface: every component's amplitude, frequency, direction and phase.
    pub sea: Arc<Sea>,
    /// The spheroid of the hull: half its length and half its diameter.
    pub spheroid: Spheroid,
    /// The loads' model.
    pub loads: WaveLoadModel,
}

/// The scene key of a spectrum parameter the model refused.
fn key_of(e: &SpectrumError) -> &'static str {
    match e.name {
        "Hs" => "environment.waves.hs",
        "gamma" => "environment.waves.gamma",
        "numFreqIntervals" => "environment.waves.components",
        "omegaMax" => "environment.waves.max_frequency",
        "numDirections" => "environment.waves.directions",
        _ => "environment.waves.peak_period",
    }
}

/// The sea of `scene`, or none; refused on a linear plant and on a hull that is not a body
/// of revolution (no wave-load model: the Otter's pontoons, an open-frame ROV).
pub(crate) fn waves_of(scene: &Scene, hull: &Hull) -> Result<Option<WavesPlan>, SimError> {
    let Some(spec) = scene.environment.waves else {
        return Ok(None);
    };
    if scene.plant.kind.is_linear() {
        return Err(scene_err(
            "environment.waves",
            "waves act on the nonlinear vehicle; a linear plane model has no position or depth \
             for them (use `[plant] kind = \"nonlinear\"`)",
        ));
    }
    let Hull::Revolution(profile) = hull else {
        return Err(unsupported(
            "environment.waves",
            format!(
                "fathom's wave loads act on a submerged spheroid, the hull of revolution of \
                 nps-auv2 and remus100; the {} has no wave-load model in fathom (a vessel at \
                 the surface needs MSS's RAO tables of a ship, see docs/ENVIRONMENT.md)",
                scene.vehicle.model.name()
            ),
        ));
    };
    let spheroid = Spheroid::new(profile.length() / 2.0, profile.d / 2.0)
        .map_err(|e| scene_err("vehicle", e.to_string()))?;
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    rng.set_stream(SEA_STREAM);
    let mut uniform = || crate::environment::unit_open(&mut rng);
    let spectrum = match spec.spectrum {
        WaveSpectrumSpec::ModifiedPm => SeaSpectrum::ModifiedPm,
        WaveSpectrumSpec::Jonswap { gamma } => SeaSpectrum::Jonswap { gamma },
        WaveSpectrumSpec::Torsethaugen => SeaSpectrum::Torsethaugen,
    };
    let w0 = 2.0 * std::f64::consts::PI / spec.peak_period;
    let drawn = directional(
        spectrum,
        spec.hs,
        w0,
        spec.components as usize,
        spec.max_frequency,
        spec.directions.map(|n| n as usize),
        &mut uniform,
    )
    .map_err(|e| {
        scene_err(
            key_of(&e),
            format!("{e} (w0 = 2 pi / peak_period = {w0} rad/s)"),
        )
    })?;
    let sea = Sea::new(&drawn, spec.direction_deg.to_radians(), &mut uniform);
    Ok(Some(WavesPlan {
        spec,
        sea: Arc::new(sea),
        spheroid,
        loads: match spec.loads {
            WaveLoadsSpec::FroudeKrylov => WaveLoadModel::FroudeKrylov,
            WaveLoadsSpec::Mss => WaveLoadModel::Mss,
        },
    }))
}
